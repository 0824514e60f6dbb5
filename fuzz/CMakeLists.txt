# libFuzzer targets of everything that reads input from outside: files, wire samples, command
# lines. scripts/fuzz.sh runs one (seed corpus: fuzz/corpus/<target>/); ctest runs a smoke of
# each (label "fuzz"), with the same limits as the long runs.
function(graspga_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_smoke_${name}
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${name} ${GRASPGA_FUZZ_SMOKE_SECONDS}
            ${CMAKE_BINARY_DIR})
  # A fixed seed: the smoke mutates the same inputs on every run, so a finding is repeatable
  # and CI does not pass or fail by luck. Long runs (scripts/fuzz.sh by hand) draw their own.
  set_tests_properties(fuzz_smoke_${name} PROPERTIES LABELS fuzz TIMEOUT 600
    ENVIRONMENT GRASPGA_FUZZ_SEED=1)
endfunction()

set(GRASPGA_FUZZ_SMOKE_SECONDS 30 CACHE STRING "Seconds each fuzz target runs under ctest")

graspga_fuzzer(point_file_fuzzer LIBS graspga_io)
graspga_fuzzer(mesh_file_fuzzer LIBS graspga_io)
graspga_fuzzer(goal_conversion_fuzzer LIBS graspga_protocol)
graspga_fuzzer(command_line_fuzzer LIBS graspga_app_options graspga_dds_server)
graspga_fuzzer(run_json_fuzzer LIBS graspga_run_json)

# Writes the seed corpus of goal_conversion_fuzzer from real samples (not a fuzz target).
add_executable(goal_seeds goal_seeds.cc)
target_link_libraries(goal_seeds PRIVATE graspga_protocol)

# What scripts/sanitize.sh smoke builds: the fuzz targets and the unit-test binaries.
add_custom_target(graspga_fuzz_smoke DEPENDS point_file_fuzzer mesh_file_fuzzer
  goal_conversion_fuzzer command_line_fuzzer run_json_fuzzer goal_seeds
  core_common_tests core_geometry_tests core_quality_tests core_search_tests core_request_tests
  io_tests protocol_tests fleet_rules_tests app_tests hand_model_tests hand_fitting_tests viz_tests)
