graspga_test_binary(app_tests LABEL unit
  SOURCES
    offline_options_test.cc
    graspga_offline_test.cc
    graspga_optimum_test.cc
  LIBS graspga_app_options nlohmann_json::nlohmann_json)
target_compile_definitions(app_tests PRIVATE
  GRASPGA_OFFLINE_BIN="$<TARGET_FILE:graspga-offline>"
  GRASPGA_OPTIMUM_BIN="$<TARGET_FILE:graspga-optimum>"
  GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(app_tests graspga-offline graspga-optimum)

# graspga-optimum's exhaustive pass, fast evaluator against the Qhull reference.
graspga_test_binary(optimum_agreement_tests LABEL agreement
  SOURCES graspga_optimum_agreement_test.cc
  LIBS graspga_request nlohmann_json::nlohmann_json)
target_compile_definitions(optimum_agreement_tests PRIVATE
  GRASPGA_OPTIMUM_BIN="$<TARGET_FILE:graspga-optimum>")
add_dependencies(optimum_agreement_tests graspga-optimum)
