graspga_test_binary(protocol_tests LABEL unit
  SOURCES
    goal_conversion_test.cc
    ros2_services_test.cc
    security_test.cc
    wire_fields_test.cc
  LIBS graspga_protocol)
target_include_directories(protocol_tests PRIVATE ${CMAKE_BINARY_DIR}/protocol/generated)
add_dependencies(protocol_tests graspga_protocol)

# The fleet's rules without DDS: unit tests of each state machine, and the seeded simulation
# of many servers and clients under faults (10,000 seeds across four shards).
add_library(graspga_fleet_simulation STATIC fleet_simulation.cc)
target_link_libraries(graspga_fleet_simulation PUBLIC graspga_fleet_rules)
graspga_test_binary(fleet_rules_tests LABEL unit
  SOURCES
    delivery_machine_test.cc
    fleet_machine_test.cc
    fleet_simulation_test.cc
  LIBS graspga_fleet_simulation)
add_executable(graspga-fleet-sim fleet_sim_main.cc)
target_link_libraries(graspga-fleet-sim PRIVATE graspga_fleet_simulation)
