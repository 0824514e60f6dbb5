#include "core/quality/grasp_evaluator.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace graspga {

GraspProblem::GraspProblem(PointSet points, ContactModel model)
    : points_(std::move(points)), model_(model) {
  validate_point_set(points_);
  validate_contact_model(model_);
  frame_ = make_wrench_frame(points_.positions);
}

GraspProblem::GraspProblem(PointSet points, ContactModel model, const WrenchFrame& frame)
    : points_(std::move(points)), model_(model), frame_(frame) {
  validate_point_set(points_);
  validate_contact_model(model_);
  if (!frame_.centroid.allFinite()) {
    throw std::invalid_argument("wrench frame centroid is not finite");
  }
  if (!std::isfinite(frame_.torque_scale) || !(frame_.torque_scale > 0.0)) {
    throw std::invalid_argument("wrench frame torque scale " + std::to_string(frame_.torque_scale) +
                                " is not a positive number");
  }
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
