# The wire contract: C++ types generated from the IDL at build time by fastddsgen (never
# committed). One library, graspga_idl, for the server and every client.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(GRASPGA_IDL_FILES
  unique_identifier_msgs
  builtin_interfaces
  std_msgs
  geometry_msgs
  sensor_msgs
  visualization_msgs
  action_msgs
  graspga
  rmw_dds_common
)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(idl_sources)
set(generated_sources)
foreach(name IN LISTS GRASPGA_IDL_FILES)
  list(APPEND idl_sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  list(APPEND generated_sources
    ${generated_dir}/${name}.cxx
    ${generated_dir}/${name}PubSubTypes.cxx
    ${generated_dir}/${name}.h
    ${generated_dir}/${name}PubSubTypes.h)
endforeach()

add_custom_command(
  OUTPUT ${generated_sources}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${generated_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${generated_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${generated_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_sources}
  DEPENDS ${idl_sources}
  COMMENT "Generating DDS types from idl/ with fastddsgen"
  VERBATIM)

# The headers are outputs too, so that every consumer recompiles after the IDL changes.
add_library(graspga_idl STATIC ${generated_sources})
target_include_directories(graspga_idl SYSTEM PUBLIC ${generated_dir})
target_link_libraries(graspga_idl PUBLIC fastrtps fastcdr)
# Generated code is not ours to keep warning-clean.
target_compile_options(graspga_idl PRIVATE -w)
set_target_properties(graspga_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Installation: graspga::idl and every generated header (whatever IDL files there are), at the
# top of include/graspga as the sources include them ("graspga.h").
graspga_export_library(graspga_idl idl)
install(DIRECTORY ${generated_dir}/ DESTINATION ${GRASPGA_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
