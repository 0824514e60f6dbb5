# graspga_io_readers: the file readers: meshes (assimp, in a child process), point files (PLY,
# text), and CGAL's normal estimation, the reference for graspga's own (core/geometry).
add_library(graspga_io_readers
  child_process.cc
  file_bytes.cc
  mesh_file.cc
  point_file.cc
  ply_format.cc
  cgal_normal_estimation.cc
  convex_hull.cc
)
target_include_directories(graspga_io_readers PUBLIC ${PROJECT_SOURCE_DIR})
# CGAL's jet fitting needs its Eigen backend (CGAL_EIGEN3_ENABLED).
include(CGAL_Eigen3_support)
target_link_libraries(graspga_io_readers PUBLIC graspga_request graspga_hand_model
  PRIVATE assimp::assimp CGAL::CGAL CGAL::Eigen3_support)
set_target_properties(graspga_io_readers PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The built-in duck's mesh, read from Debian's assimp-testmodels when graspga is built and
# embedded (io/builtin_meshes.h): loading the duck reads no file at run time.
set(GRASPGA_ASSIMP_MODELS_DIR /usr/share/assimp/models)
add_executable(graspga-embed-mesh embed_mesh.cc)
target_link_libraries(graspga-embed-mesh PRIVATE graspga_io_readers)
set(builtin_duck ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_duck_mesh.cc)
add_custom_command(
  OUTPUT ${builtin_duck}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND graspga-embed-mesh ${GRASPGA_ASSIMP_MODELS_DIR}/Collada/duck.dae ${builtin_duck} duck
  DEPENDS graspga-embed-mesh ${GRASPGA_ASSIMP_MODELS_DIR}/Collada/duck.dae
  COMMENT "Embedding the built-in duck's mesh from Collada/duck.dae"
  VERBATIM)

# graspga_io: object names and files turned into core PointSets, hand names and files into
# hand models.
add_library(graspga_io object_source.cc hand_file.cc ${builtin_duck})
target_link_libraries(graspga_io PUBLIC graspga_io_readers graspga_hand_model)
set_target_properties(graspga_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The graspga.run/1 JSON record (docs/run-schema.md), shared by every program that writes runs.
add_library(graspga_run_json run_json.cc)
target_include_directories(graspga_run_json PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspga_run_json PUBLIC graspga_request nlohmann_json::nlohmann_json)
set_target_properties(graspga_run_json PROPERTIES POSITION_INDEPENDENT_CODE ON)
