# graspga_client: C++ client library of the graspga/plan_grasps DDS action.
add_library(graspga_client client_impl.cc client_attach.cc client_delivery.cc client_tracking.cc
  graspga_client.cc observer.cc)
target_include_directories(graspga_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspga_client PUBLIC graspga_protocol Threads::Threads)
set_target_properties(graspga_client PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(graspga-request graspga_request.cc)
target_link_libraries(graspga-request PRIVATE graspga_client graspga_cli graspga_io graspga_run_json)

# Installation: graspga::client (find_package(graspga)), its headers and graspga-request.
graspga_export_library(graspga_client client)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${GRASPGA_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(TARGETS graspga-request RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
