# Interoperability with a second DDS vendor: graspga-cyclone-client, a C client on Cyclone DDS's
# C API with its types generated from the same idl/ by Cyclone's idlc, against graspga-server
# (Fast DDS). Skipped without Debian's cyclonedds-dev and cyclonedds-tools.
#
# Standalone (for development against an already built server):
#   project(x C CXX) + add_subdirectory(<repo>/tests/interop interop), configured with
#   -DGRASPGA_SERVER_BIN=<build>/bin/graspga-server
#   -DGRASPGA_PROFILES_DIR=<build>/share/graspga/profiles
find_package(CycloneDDS QUIET)
find_program(GRASPGA_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT GRASPGA_IDLC)
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: "
                 "skipping graspga-cyclone-client and the cyclone_interop test")
  return()
endif()

set(GRASPGA_SERVER_BIN "" CACHE FILEPATH
    "graspga-server for the cyclone_interop test (empty: this build's graspga-server target)")
set(GRASPGA_PROFILES_DIR "" CACHE PATH
    "Directory holding udp_only.xml (empty: this build's share/graspga/profiles)")

enable_language(C)

# Plain CDR (XCDR1) as fastddsgen's types: idlc -x final. @appendable would make Cyclone write
# XCDR2, which nothing matches.
get_filename_component(idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/../../idl ABSOLUTE)
set(idl_names unique_identifier_msgs builtin_interfaces std_msgs geometry_msgs action_msgs graspga)
set(idl_files)
set(generated_c)
foreach(name IN LISTS idl_names)
  list(APPEND idl_files ${idl_dir}/${name}.idl)
  list(APPEND generated_c ${CMAKE_CURRENT_BINARY_DIR}/${name}.c)
endforeach()
idlc_generate(TARGET graspga_cyclone_idl FILES ${idl_files} INCLUDES ${idl_dir}
              DEFAULT_EXTENSIBILITY final)
# Generated code is not ours to keep warning-clean (-Wpedantic comes from the top level).
set_source_files_properties(${generated_c} PROPERTIES COMPILE_OPTIONS -w)

add_executable(graspga-cyclone-client cyclone_client.c)
target_link_libraries(graspga-cyclone-client PRIVATE graspga_cyclone_idl CycloneDDS::ddsc m)
set_target_properties(graspga-cyclone-client PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

if(GRASPGA_SERVER_BIN)
  set(server_bin ${GRASPGA_SERVER_BIN})
elseif(TARGET graspga-server)
  set(server_bin $<TARGET_FILE:graspga-server>)
else()
  message(STATUS "No graspga-server (set GRASPGA_SERVER_BIN): skipping the cyclone_interop test")
  return()
endif()
if(GRASPGA_PROFILES_DIR)
  set(profiles_dir ${GRASPGA_PROFILES_DIR})
else()
  set(profiles_dir ${CMAKE_BINARY_DIR}/share/graspga/profiles)
endif()

# Domain 142 (140..149 are the interop tests'). The driver prints the latency figures; it fails
# on a stall over 2.5 s, not on latency (timing targets belong in benchmarks).
add_test(NAME cyclone_interop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop.sh $<TARGET_FILE:graspga-cyclone-client>
          ${server_bin} ${profiles_dir}/udp_only.xml 142)
set_tests_properties(cyclone_interop PROPERTIES TIMEOUT 600)
