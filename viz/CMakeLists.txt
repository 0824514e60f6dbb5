# graspga_viz: a run in ROS 2's own message types for RViz2 and Foxglove (docs/ros2.md): the
# messages of the server's viz topics and of MCAP exports, and their ros2msg schemas embedded
# from idl/ros. Pure functions of a run's data; the DDS writers are the server's.
set(viz_msgs
  sensor_msgs/msg/PointCloud2.msg sensor_msgs/msg/PointField.msg
  sensor_msgs/msg/CompressedImage.msg std_msgs/msg/Header.msg std_msgs/msg/ColorRGBA.msg
  builtin_interfaces/msg/Time.msg builtin_interfaces/msg/Duration.msg
  geometry_msgs/msg/Point.msg geometry_msgs/msg/Quaternion.msg geometry_msgs/msg/Pose.msg
  geometry_msgs/msg/Vector3.msg geometry_msgs/msg/PoseArray.msg
  visualization_msgs/msg/Marker.msg visualization_msgs/msg/MarkerArray.msg
  visualization_msgs/msg/UVCoordinate.msg visualization_msgs/msg/MeshFile.msg
  graspga_interfaces/msg/GenerationStats.msg)
set(msg_roots ${PROJECT_SOURCE_DIR}/idl/ros/upstream ${PROJECT_SOURCE_DIR}/idl/ros)
set(msg_files)
foreach(msg IN LISTS viz_msgs)
  foreach(root IN LISTS msg_roots)
    if(EXISTS ${root}/${msg})
      list(APPEND msg_files ${root}/${msg})
    endif()
  endforeach()
endforeach()
string(REPLACE ";" "," msg_list "${viz_msgs}")
string(REPLACE ";" "," root_list "${msg_roots}")
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2msg_data.cc)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DMSGS=${msg_list} -DDIRS=${root_list} -DOUTPUT=${embedded}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_msgs.cmake
  DEPENDS ${msg_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_msgs.cmake
  COMMENT "Embedding the viz topics' ROS 2 .msg files from idl/ros"
  VERBATIM)

add_library(graspga_viz viz_messages.cc viz_recording.cc ${embedded})
target_include_directories(graspga_viz PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspga_viz PUBLIC graspga_protocol graspga_hand_fitting graspga_idl)
set_target_properties(graspga_viz PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_viz viz)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${GRASPGA_INSTALL_INCLUDEDIR}/viz
        FILES_MATCHING PATTERN "*.h")
