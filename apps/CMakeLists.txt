add_library(graspga_app_options command_line.cc offline_options.cc optimum_options.cc
  grasp_table.cc)
target_include_directories(graspga_app_options PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(graspga_app_options PUBLIC graspga_core)

add_executable(graspga-offline graspga_offline.cc)
target_link_libraries(graspga-offline PRIVATE graspga_app_options graspga_io graspga_run_json)

add_executable(graspga-optimum graspga_optimum.cc)
target_link_libraries(graspga-optimum PRIVATE graspga_app_options graspga_io
                                              nlohmann_json::nlohmann_json)

# Installation
install(TARGETS graspga-offline graspga-optimum RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
