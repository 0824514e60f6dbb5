# graspga_search: the searches over grasps (the paper's GA, random search, explore, climb,
# exhaustive, certify), their archive and bookkeeping, the hand's constraints and the planner.
add_library(graspga_search
  archive.cc
  search_types.cc
  search.cc
  search_progress.cc
  genetic_algorithm.cc
  random_search.cc
  explore_search.cc
  climb_search.cc
  local_optima.cc
  exhaustive_search.cc
  certify_search.cc
  hand_constraints.cc
  planner.cc
)
target_link_libraries(graspga_search PUBLIC graspga_quality)
set_target_properties(graspga_search PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_search search)
