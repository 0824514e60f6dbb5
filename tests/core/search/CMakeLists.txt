graspga_test_binary(core_search_tests LABEL unit
  SOURCES
    archive_test.cc
    genetic_algorithm_test.cc
    random_search_test.cc
    explore_search_test.cc
    climb_search_test.cc
    local_optima_test.cc
    exhaustive_search_test.cc
    certify_search_test.cc
    search_test.cc
    hand_constraints_test.cc
    planner_test.cc
  LIBS graspga_search)
