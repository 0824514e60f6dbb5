# graspga_geometry: point sets, triangle meshes and their sampling, the built-in shapes,
# neighbours, normal estimation and the hand's pose from its contacts.
add_library(graspga_geometry
  point_set.cc
  triangle_mesh.cc
  shapes.cc
  point_neighbours.cc
  normal_estimation.cc
  grasp_pose.cc
)
target_link_libraries(graspga_geometry PUBLIC graspga_common Eigen3::Eigen)
set_target_properties(graspga_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_geometry geometry)
