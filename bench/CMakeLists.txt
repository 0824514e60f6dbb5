# Benchmarks (Google Benchmark) live here.

# graspga-service-bench: the DDS service's latency, throughput and memory (docs/performance.md).
add_executable(graspga-service-bench service_bench.cc)
target_include_directories(graspga-service-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)
target_link_libraries(graspga-service-bench PRIVATE graspga_client graspga_io)
target_compile_definitions(graspga-service-bench PRIVATE
  GRASPGA_SERVER_BIN="$<TARGET_FILE:graspga-server>"
  GRASPGA_PROFILES_DIR="${CMAKE_BINARY_DIR}/share/graspga/profiles")
add_dependencies(graspga-service-bench graspga-server)
