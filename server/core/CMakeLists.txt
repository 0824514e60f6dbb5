# graspga_core: the method itself. Pure C++ over Eigen and reentrant Qhull;
# no transport, no file formats, no global state.
add_library(graspga_core
  point_set.cc
  triangle_mesh.cc
  shapes.cc
  contact_model.cc
  qhull_quality.cc
  grasp_evaluator.cc
  origin_containment.cc
  expanding_polytope.cc
  minkowski_support.cc
  fast_grasp_evaluator.cc
  evaluator_factory.cc
  exhaustive_search.cc
  archive.cc
  genetic_algorithm.cc
  random_search.cc
  point_neighbours.cc
  normal_estimation.cc
  explore_search.cc
  climb_search.cc
  search_types.cc
  search.cc
  plan_parameters.cc
  run_record.cc
  search_progress.cc
  batch_evaluator.cc
  grasp_pose.cc
  grasp_measures.cc
  hand_constraints.cc
  planner.cc
)
target_include_directories(graspga_core PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(graspga_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE Qhull::qhull_r)
set_target_properties(graspga_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Installation: graspga::core (the client's plan parameters and records) and its headers.
graspga_export_library(graspga_core core)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${GRASPGA_INSTALL_INCLUDEDIR}/core
        FILES_MATCHING PATTERN "*.h")
