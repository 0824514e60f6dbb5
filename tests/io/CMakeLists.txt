graspga_test_binary(io_tests
  SOURCES
    mesh_file_test.cc
    point_file_test.cc
    normal_estimation_test.cc
    object_source_test.cc
  LIBS graspga_io)
