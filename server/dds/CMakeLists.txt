# graspga_dds: the DDS adapter around the core: topic names and QoS, goal conversion, the server.
add_library(graspga_dds_common
  action_topics.cc
  goal_conversion.cc
  participant.cc
)
target_include_directories(graspga_dds_common PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(graspga_dds_common PUBLIC graspga_core graspga_idl graspga_run_json fastrtps)
set_target_properties(graspga_dds_common PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(graspga_dds_server grasp_server.cc)
target_link_libraries(graspga_dds_server PUBLIC graspga_dds_common PRIVATE graspga_io Threads::Threads)

add_executable(graspga-server server_main.cc)
target_link_libraries(graspga-server PRIVATE graspga_dds_server Threads::Threads)

# Fast DDS transport profiles, copied beside the binaries at build time.
foreach(profile udp_only large_samples)
  configure_file(profiles/${profile}.xml ${CMAKE_BINARY_DIR}/share/graspga/profiles/${profile}.xml COPYONLY)
endforeach()
