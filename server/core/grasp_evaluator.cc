#include "core/grasp_evaluator.h"

#include <utility>

namespace graspga {

GraspProblem::GraspProblem(PointSet points, ContactModel model)
    : points_(std::move(points)), model_(model) {
  validate_point_set(points_);
  validate_contact_model(model_);
  frame_ = make_wrench_frame(points_.positions);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> GraspProblem::wrenches(const Grasp& grasp) const {
  return grasp_wrenches(points_, frame_, model_, grasp);
}

HullQuality QhullGraspEvaluator::evaluate(const Grasp& grasp) {
  const auto primitive = problem_.wrenches(grasp);  // validates the indices first
  if (has_repeated_index(grasp)) return HullQuality{0.0, 0, true};
  if (problem_.model().metric == QualityMetric::kL1) return hull_.evaluate(primitive);
  return hull_.evaluate(minkowski_wrenches(primitive, problem_.model().cone_edges));
}

}  // namespace graspga
