# Benchmarks (Google Benchmark) live here.

# graspga-service-bench: the DDS service's latency, throughput and memory (docs/performance.md).
add_executable(graspga-service-bench service_bench.cc)
target_include_directories(graspga-service-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
target_link_libraries(graspga-service-bench PRIVATE graspga_client graspga_io)
target_compile_definitions(graspga-service-bench PRIVATE
  GRASPGA_SERVER_BIN="$<TARGET_FILE:graspga-server>"
  GRASPGA_PROFILES_DIR="${CMAKE_BINARY_DIR}/share/graspga/profiles"
  GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(graspga-service-bench graspga-server)

# graspga-evaluator-bench: cost per grasp of the Qhull reference and the fast evaluator (its
# force-closure test and epsilon), with the speed-up measured in the same run.
add_executable(graspga-evaluator-bench evaluator_bench.cc)
target_link_libraries(graspga-evaluator-bench PRIVATE graspga_io benchmark::benchmark)

# graspga-agreement: fast evaluator against the Qhull reference on the built-in objects.
add_executable(graspga-agreement agreement.cc)
target_link_libraries(graspga-agreement PRIVATE graspga_io)
if(GRASPGA_BUILD_TESTS)
  add_test(NAME agreement_builtin_objects COMMAND graspga-agreement --grasps 400 --closure 40)
  set_tests_properties(agreement_builtin_objects PROPERTIES LABELS agreement TIMEOUT 600)
endif()

# graspga-search-bench: wall time of whole GA and random searches (the paper's Table I workload
# and its full GA run), threads 1 and all (docs/performance.md).
add_executable(graspga-search-bench search_bench.cc)
target_link_libraries(graspga-search-bench PRIVATE graspga_io)

# graspga-reproduce: the paper's experiment and its sensitivity variants (docs/reproduction.md);
# bench/reproduce_report.py makes the tables and figures. CI runs the quick mode.
add_executable(graspga-reproduce reproduce.cc)
target_link_libraries(graspga-reproduce PRIVATE graspga_io graspga_app_options)
if(GRASPGA_BUILD_TESTS)
  # The reproduction's quick mode as a smoke test: every variant runs, the report and its
  # figures are made from what it wrote.
  add_test(NAME reproduce_quick
    COMMAND sh -c "\"$1\" --quick --out \"$2\" && ${Python3_EXECUTABLE} \"$3\" \"$2\""
            reproduce_quick $<TARGET_FILE:graspga-reproduce> ${CMAKE_BINARY_DIR}/reproduce-quick
            ${PROJECT_SOURCE_DIR}/bench/reproduce_report.py)
  set_tests_properties(reproduce_quick PROPERTIES LABELS reproduce TIMEOUT 900)
  # Bad command lines exit with status 2 and a message naming the problem (pinned here).
  foreach(case
      "unknown_variant|--out x --variants paper,nope|graspga-reproduce: unknown variant 'nope' (expected one of paper, fixed_set,"
      "missing_out|--quick|graspga-reproduce: --out DIR is required"
      "bad_repetitions|--out x --repetitions 0|graspga-reproduce: --repetitions: 0 is outside [1, 100000]"
      "not_an_integer|--out x --threads two|graspga-reproduce: --threads: expected an integer, got 'two'")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 arguments)
    list(GET parts 2 message)
    separate_arguments(arguments)
    add_test(NAME reproduce_rejects_${name}
      COMMAND sh -c "out=$(\"$0\" \"$@\" 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && printf '%s' \"$out\" | grep -qF -- \"$GRASPGA_EXPECTED\""
              $<TARGET_FILE:graspga-reproduce> ${arguments})
    set_tests_properties(reproduce_rejects_${name} PROPERTIES LABELS reproduce
      ENVIRONMENT "GRASPGA_EXPECTED=${message}")
  endforeach()
endif()

# graspga-soak: many goals from many concurrent clients against one server process; goals lost,
# rejections by reason, the server's RSS and descriptors over the run (docs/performance.md).
add_executable(graspga-soak soak.cc soak_plan.cc)
target_include_directories(graspga-soak PRIVATE ${PROJECT_SOURCE_DIR}/tests/server ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspga-soak PRIVATE graspga_client graspga_io Threads::Threads)
target_compile_definitions(graspga-soak PRIVATE GRASPGA_SERVER_BIN="$<TARGET_FILE:graspga-server>")
add_dependencies(graspga-soak graspga-server)
if(GRASPGA_BUILD_TESTS)
  # A short soak: fails if any goal does not end as planned.
  add_test(NAME soak_short COMMAND graspga-soak --goals 100 --clients 2 --domain 171)
  set_tests_properties(soak_short PROPERTIES LABELS soak TIMEOUT 120)
endif()

# graspga-hand-bench: the share of force-closure grasps each bundled hand can make on each
# bundled object, and the time of a fit (docs/hands.md). CI runs its quick mode.
add_executable(graspga-hand-bench hand_bench.cc)
target_link_libraries(graspga-hand-bench PRIVATE graspga_io graspga_hand_fitting)
if(GRASPGA_BUILD_TESTS)
  add_test(NAME hand_bench_quick COMMAND graspga-hand-bench --quick)
  set_tests_properties(hand_bench_quick PROPERTIES LABELS unit TIMEOUT 300)
endif()
