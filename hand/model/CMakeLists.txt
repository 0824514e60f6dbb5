# graspga_hand_model: hands as data, a URDF (urdfdom) and a description (yaml-cpp) turned into KDL
# chains, joint limits and collision primitives; the bundled hands embedded from hand/data/.
set(bundled_hands allegro4 barrett3)
set(hand_data ${PROJECT_SOURCE_DIR}/hand/data)
set(hand_files)
foreach(hand IN LISTS bundled_hands)
  list(APPEND hand_files ${hand_data}/${hand}.yaml ${hand_data}/${hand}.urdf)
endforeach()
string(REPLACE ";" "," hand_names "${bundled_hands}")
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/generated/bundled_hand_data.cc)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DHANDS=${hand_names} -DDATA_DIR=${hand_data}
          -DOUTPUT=${embedded} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_hands.cmake
  DEPENDS ${hand_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_hands.cmake
  COMMENT "Embedding the bundled hands from hand/data/"
  VERBATIM)

add_library(graspga_hand_model hand_model.cc hand_description.cc bundled_hands.cc ${embedded})
target_include_directories(graspga_hand_model PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS}
  PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(graspga_hand_model PUBLIC Eigen3::Eigen ${orocos_kdl_LIBRARIES}
  PRIVATE ${urdfdom_LIBRARIES} yaml-cpp)
set_target_properties(graspga_hand_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_hand_model hand_model)
