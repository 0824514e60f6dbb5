# The offline programs: graspga-offline (one run in this process) and graspga-optimum (the
# exhaustive optimum), over the engine and the readers.
add_library(graspga_app_options offline_options.cc optimum_options.cc)
target_link_libraries(graspga_app_options PUBLIC graspga_cli)

add_executable(graspga-offline graspga_offline.cc)
target_link_libraries(graspga-offline PRIVATE graspga_app_options graspga_io graspga_run_json
                                              graspga_hand_fitting)

add_executable(graspga-optimum graspga_optimum.cc optimum_certify.cc optimum_record.cc)
target_link_libraries(graspga-optimum PRIVATE graspga_app_options graspga_io
                                              nlohmann_json::nlohmann_json)

# Installation
install(TARGETS graspga-offline graspga-optimum RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
