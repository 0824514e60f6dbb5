graspga_test_binary(dds_tests
  SOURCES
    goal_conversion_test.cc
    grasp_service_test.cc
    graspga_request_test.cc
  LIBS graspga_client graspga_io nlohmann_json::nlohmann_json)
target_compile_definitions(dds_tests PRIVATE
  GRASPGA_SERVER_BIN="$<TARGET_FILE:graspga-server>"
  GRASPGA_REQUEST_BIN="$<TARGET_FILE:graspga-request>"
  GRASPGA_PROFILES_DIR="${CMAKE_BINARY_DIR}/share/graspga/profiles")
add_dependencies(dds_tests graspga-server graspga-request)
