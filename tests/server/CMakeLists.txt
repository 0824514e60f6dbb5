graspga_test_binary(server_tests LABEL dds
  SOURCES
    delivery_test.cc
    fleet_test.cc
    grasp_service_test.cc
    hand_service_test.cc
    graspga_request_test.cc
    hostile_samples_test.cc
    packet_loss_test.cc
    ros2_action_test.cc
    security_test.cc
    server_options_test.cc
  LIBS graspga_client graspga_dds_server graspga_io graspga_run_json graspga_hand_fitting
       nlohmann_json::nlohmann_json)
target_compile_definitions(server_tests PRIVATE
  GRASPGA_SERVER_BIN="$<TARGET_FILE:graspga-server>"
  GRASPGA_REQUEST_BIN="$<TARGET_FILE:graspga-request>"
  GRASPGA_PROFILES_DIR="${CMAKE_BINARY_DIR}/share/graspga/profiles")
add_dependencies(server_tests graspga-server graspga-request)
