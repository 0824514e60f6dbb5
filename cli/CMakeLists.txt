# graspga_cli: the command-line adapter every program shares: the request fields as flags
# (from the request table), usage errors, the grasp table printed at the end of a run.
add_library(graspga_cli command_line.cc grasp_table.cc)
target_link_libraries(graspga_cli PUBLIC graspga_request)
set_target_properties(graspga_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
