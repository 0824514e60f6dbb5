# graspga_quality: the contact model and wrenches, the Ferrari-Canny epsilon (the Qhull
# reference and the exact fast evaluator), batches of evaluations and the other measures.
# Qhull stays private: the fast evaluator hands it the few grasps it cannot certify.
add_library(graspga_quality
  contact_model.cc
  qhull_quality.cc
  grasp_evaluator.cc
  origin_containment.cc
  expanding_polytope.cc
  minkowski_support.cc
  fast_grasp_evaluator.cc
  evaluator_factory.cc
  batch_evaluator.cc
  grasp_measures.cc
)
target_link_libraries(graspga_quality PUBLIC graspga_geometry PRIVATE Qhull::qhull_r)
set_target_properties(graspga_quality PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_quality quality)
