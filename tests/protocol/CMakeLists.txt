graspga_test_binary(protocol_tests LABEL unit
  SOURCES
    goal_conversion_test.cc
    ros2_services_test.cc
    security_test.cc
    wire_fields_test.cc
  LIBS graspga_protocol)
target_include_directories(protocol_tests PRIVATE ${CMAKE_BINARY_DIR}/protocol/generated)
add_dependencies(protocol_tests graspga_protocol)
