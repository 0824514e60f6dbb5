graspga_test_binary(io_tests LABEL unit
  SOURCES
    child_process_test.cc
    mesh_file_test.cc
    point_file_test.cc
    cgal_normal_estimation_test.cc
    object_source_test.cc
    run_json_test.cc
    hand_file_test.cc
  LIBS graspga_io graspga_run_json graspga_hand_fitting)
