graspga_test_binary(core_tests LABEL unit
  SOURCES
    point_set_test.cc
    triangle_mesh_test.cc
    shapes_test.cc
    contact_model_test.cc
    qhull_quality_test.cc
    grasp_evaluator_test.cc
    origin_containment_test.cc
    expanding_polytope_test.cc
    minkowski_support_test.cc
    fast_grasp_evaluator_test.cc
    evaluator_factory_test.cc
    exhaustive_search_test.cc
    archive_test.cc
    genetic_algorithm_test.cc
    random_search_test.cc
    point_neighbours_test.cc
    normal_estimation_test.cc
    explore_search_test.cc
    climb_search_test.cc
    search_test.cc
    grasp_measures_test.cc
    batch_evaluator_test.cc
    grasp_pose_test.cc
    hand_constraints_test.cc
    planner_test.cc
  LIBS graspga_core)
