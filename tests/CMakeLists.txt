# One gtest binary per module; the files mirror the source tree. LABEL: "unit" (no DDS, no
# other process but the program under test) or "dds" (real participants), for ctest -L.
function(graspga_test_binary name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${ARG_LABEL})
endfunction()

add_subdirectory(core)
add_subdirectory(hand)
add_subdirectory(io)
add_subdirectory(apps)
add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(interop)
add_subdirectory(chaos)
add_subdirectory(ros)
add_subdirectory(viz)
add_subdirectory(install)

# The architecture (docs/architecture.md): no library includes upward, no Python import cycle,
# no oversized file; and the check itself, on a copy of the tree with violations planted.
add_test(NAME architecture_check
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-architecture.py)
add_test(NAME architecture_check_self_test
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/architecture)
set_tests_properties(architecture_check architecture_check_self_test PROPERTIES TIMEOUT 120 LABELS unit)

# The reproduction and optimality reports (bench/*.py) on synthetic data; the gaps script plans
# tiny real runs through this build's Python module; the big-objects bench runs its smoke.
add_test(NAME bench_report_tests
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/bench)
set_tests_properties(bench_report_tests PROPERTIES TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRASPGA_BUILD_DIR=${CMAKE_BINARY_DIR}")

# The Python front: pytest against real graspga-server processes and SQLite files. Uses the
# installed console script (.venv/bin/graspga) when scripts/install-python.sh has made it.
add_test(NAME python_tests
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/client/python/tests)
# ThreadSanitizer builds: a shim that scripts/sanitize.sh tsan preloads into every process, so
# that ThreadSanitizer sees Fast DDS's timed-mutex locks (tests/sanitizers/tsan_clocklock.cc).
if(GRASPGA_SANITIZE MATCHES "thread")
  add_library(graspga_tsan_clocklock SHARED sanitizers/tsan_clocklock.cc)
endif()

# A sanitizer build's extension needs the runtime loaded first, and libstdc++ with it: CPython
# does not link it, and the runtime's __cxa_throw interceptor, finding no real one at start-up,
# aborted the first C++ exception the extension threw ("CHECK failed ... real___cxa_throw").
# CPython's own allocations at exit are not leaks of ours; Fast DDS's type-mismatched delete is
# set aside as scripts/sanitize.sh does.
set(python_sanitizer_env "")
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
if(GRASPGA_SANITIZE MATCHES "address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(python_sanitizer_env
      "LD_PRELOAD=${asan_runtime}:${cxx_runtime};ASAN_OPTIONS=detect_leaks=0:new_delete_type_mismatch=0")
elseif(GRASPGA_SANITIZE MATCHES "thread")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libtsan.so
                  OUTPUT_VARIABLE tsan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(python_sanitizer_env "LD_PRELOAD=${tsan_runtime}:${cxx_runtime}")
endif()
if(GRASPGA_SANITIZE)
  # This tree's package, not the release one scripts/install-python.sh put in .venv.
  set(python_sanitizer_env "${python_sanitizer_env};GRASPGA_CLI=${Python3_EXECUTABLE} -m graspga")
endif()
set_tests_properties(python_tests PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRASPGA_BUILD_DIR=${CMAKE_BINARY_DIR};${python_sanitizer_env}"
  TIMEOUT 900)

# The viewer: data transforms (node's test runner) and the page end to end in Debian's chromium
# against a real `graspga serve` (web/test/e2e.test.mjs). scripts/build-web.sh builds web/dist.
find_program(NODE node)
if(NODE)
  add_test(NAME web_unit_tests COMMAND ${NODE} --test test/transforms.test.js
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
  add_test(NAME web_e2e_tests COMMAND ${NODE} --test test/e2e.test.mjs
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
  set_tests_properties(web_e2e_tests PROPERTIES TIMEOUT 600
    ENVIRONMENT "GRASPGA_PYTHON_ENV=${python_sanitizer_env};GRASPGA_PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRASPGA_WEB_ARTIFACTS=${CMAKE_BINARY_DIR}/test-artifacts/web;GRASPGA_OFFLINE=$<TARGET_FILE:graspga-offline>")
endif()

# Server and clients in separate containers (podman), built from docker/Dockerfile.
option(GRASPGA_CONTAINER_TESTS "Run the containerized end-to-end test (needs podman, root)" ON)
if(GRASPGA_CONTAINER_TESTS)
  add_test(NAME containers_e2e COMMAND ${PROJECT_SOURCE_DIR}/tests/containers/e2e.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(containers_e2e PROPERTIES TIMEOUT 2400 RUN_SERIAL TRUE)
endif()
