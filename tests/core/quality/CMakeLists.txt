graspga_test_binary(core_quality_tests LABEL unit
  SOURCES
    contact_model_test.cc
    qhull_quality_test.cc
    grasp_evaluator_test.cc
    origin_containment_test.cc
    expanding_polytope_test.cc
    minkowski_support_test.cc
    fast_grasp_evaluator_test.cc
    evaluator_factory_test.cc
    batch_evaluator_test.cc
    grasp_measures_test.cc
  # graspga_search too: the fast evaluator is checked on the grasps GA runs find.
  LIBS graspga_quality graspga_search)
