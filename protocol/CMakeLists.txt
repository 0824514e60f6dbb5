# graspga_fleet_rules: the fleet's rules as pure state machines (no DDS, no threads, no clocks):
# the server's (fleet_machine), the client's (delivery_machine), and what both compute alike
# (fleet_rules). The fleet simulation tests them without DDS.
add_library(graspga_fleet_rules
  delivery_machine.cc
  fleet_machine.cc
  fleet_rules.cc
  uuid.cc
)
target_include_directories(graspga_fleet_rules PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(graspga_fleet_rules PROPERTIES POSITION_INDEPENDENT_CODE ON)

# graspga_protocol: what the server and every client share about the wire: goal conversion
# (the request fields through accessors generated from the IDL), topic names and QoS, the
# participant, status codes, ids and the take-listener.
set(wire_fields_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${wire_fields_dir}/wire_fields.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${wire_fields_dir}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/wire_fields.py
          ${PROJECT_SOURCE_DIR}/idl/graspga.idl ${wire_fields_dir}/wire_fields.h
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wire_fields.py ${PROJECT_SOURCE_DIR}/idl/graspga.idl
  COMMENT "Generating the request fields' wire accessors from idl/graspga.idl"
  VERBATIM)

add_library(graspga_protocol
  action_topics.cc
  fleet.cc
  goal_conversion.cc
  participant.cc
  ros2_services.cc
  security.cc
  status.cc
  ${wire_fields_dir}/wire_fields.h
)
target_include_directories(graspga_protocol PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${wire_fields_dir})
target_link_libraries(graspga_protocol PUBLIC graspga_fleet_rules graspga_request graspga_idl fastrtps)
set_target_properties(graspga_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Installation: graspga::protocol and its headers (the client's header includes them).
graspga_export_library(graspga_fleet_rules fleet_rules)
graspga_export_library(graspga_protocol protocol)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${GRASPGA_INSTALL_INCLUDEDIR}/protocol
        FILES_MATCHING PATTERN "*.h")
