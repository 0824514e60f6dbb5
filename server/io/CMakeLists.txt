# graspga_io: adapters that turn files and built-in objects into core PointSets.
# assimp reads meshes; CGAL's normal estimation is the reference for graspga's own (core/).
add_library(graspga_io
  child_process.cc
  mesh_file.cc
  point_file.cc
  cgal_normal_estimation.cc
  object_source.cc
)
target_include_directories(graspga_io PUBLIC ${PROJECT_SOURCE_DIR}/server)
# CGAL's jet fitting needs its Eigen backend (CGAL_EIGEN3_ENABLED).
include(CGAL_Eigen3_support)
target_link_libraries(graspga_io PUBLIC graspga_core
  PRIVATE assimp::assimp CGAL::CGAL CGAL::Eigen3_support)
target_compile_definitions(graspga_io PRIVATE
  GRASPGA_ASSIMP_MODELS_DIR="/usr/share/assimp/models")
set_target_properties(graspga_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The graspga.run/1 JSON record (docs/run-schema.md), shared by every program that writes runs.
add_library(graspga_run_json run_json.cc)
target_include_directories(graspga_run_json PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(graspga_run_json PUBLIC graspga_core nlohmann_json::nlohmann_json)
set_target_properties(graspga_run_json PROPERTIES POSITION_INDEPENDENT_CODE ON)
