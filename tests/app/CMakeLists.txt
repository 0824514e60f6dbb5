graspga_test_binary(app_tests LABEL unit
  SOURCES
    offline_options_test.cc
    graspga_offline_test.cc
  LIBS graspga_app_options nlohmann_json::nlohmann_json)
target_compile_definitions(app_tests PRIVATE
  GRASPGA_OFFLINE_BIN="$<TARGET_FILE:graspga-offline>")
add_dependencies(app_tests graspga-offline)
