# The fault-injection suite (tests/chaos/chaos.py, docs/dds-contract.md "Delivery"): real
# servers and clients, real faults. ctest runs each scenario once (label chaos);
# scripts/chaos.sh --repeat N runs them N times and prints the figures.
add_executable(graspga-ros2-goal-client ros2_goal_client.cc)
target_include_directories(graspga-ros2-goal-client PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(graspga-ros2-goal-client PRIVATE graspga_client graspga_io)

set(chaos_scenarios burst_kill freeze freeze_then_kill freeze_only_server restart_only_server load
    cyclone ros2)
set(chaos_domain 200)
foreach(scenario IN LISTS chaos_scenarios)
  add_test(NAME chaos_${scenario}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/chaos.py ${CMAKE_BINARY_DIR}
            --scenario ${scenario} --domain ${chaos_domain})
  set_tests_properties(chaos_${scenario} PROPERTIES LABELS chaos TIMEOUT 600)
  math(EXPR chaos_domain "${chaos_domain} + 1")
endforeach()
# Two CPU-bound processes and 8 clients: alone, so that its figures are its own.
set_tests_properties(chaos_load PROPERTIES RUN_SERIAL TRUE)
