# graspga-server: the grasp-planning service, on the protocol library (protocol/).
add_library(graspga_dds_server
  goal_book.cc
  goal_runner.cc
  grasp_server.cc
  grasp_server_fleet.cc
  grasp_server_goals.cc
  grasp_server_ros.cc
  keyed_endpoints.cc
  ros_endpoints.cc
  server_options.cc
  viz_publisher.cc
)
target_include_directories(graspga_dds_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspga_dds_server PUBLIC graspga_protocol graspga_cli graspga_viz PRIVATE graspga_io
                      graspga_hand_fitting Threads::Threads)

add_executable(graspga-server server_main.cc)
target_link_libraries(graspga-server PRIVATE graspga_dds_server Threads::Threads)

# Fast DDS transport profiles, copied beside the binaries at build time.
foreach(profile udp_only large_samples)
  configure_file(profiles/${profile}.xml ${CMAKE_BINARY_DIR}/share/graspga/profiles/${profile}.xml COPYONLY)
endforeach()

# Installation: the server, and the profiles in share/graspga/profiles as in the build tree
# (bin/ and share/ side by side: <prefix>/share/graspga/profiles/udp_only.xml).
install(TARGETS graspga-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/graspga/profiles
        FILES_MATCHING PATTERN "*.xml")
