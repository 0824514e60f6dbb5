graspga_test_binary(core_geometry_tests LABEL unit
  SOURCES
    point_set_test.cc
    triangle_mesh_test.cc
    shapes_test.cc
    point_neighbours_test.cc
    normal_estimation_test.cc
    grasp_pose_test.cc
  LIBS graspga_geometry)
