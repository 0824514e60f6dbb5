#pragma once
/// @file
/// Grasp quality of 4 indices into a point set: the fitness of the search.

#include <memory>

#include "core/geometry/point_set.h"
#include "core/quality/contact_model.h"
#include "core/quality/qhull_quality.h"

namespace graspga {

/// What is fixed for a whole request: the object, its wrench frame and the contact model.
/// Validated once on construction, then shared read-only by every evaluator (and thread).
class GraspProblem {
 public:
  /// @throws std::invalid_argument if the point set or the contact model is invalid.
  GraspProblem(PointSet points, ContactModel model);

  /// A problem with a given torque frame instead of make_wrench_frame()'s (for studies of the
  /// torque scale, e.g. torque_scale = 1: torques in the points' own units).
  /// @throws std::invalid_argument as above, or if the frame's centroid is not finite or its
  ///         torque scale not finite and > 0.
  GraspProblem(PointSet points, ContactModel model, const WrenchFrame& frame);

  const PointSet& points() const { return points_; }
  const ContactModel& model() const { return model_; }
  const WrenchFrame& frame() const { return frame_; }
  Eigen::Index size() const { return points_.size(); }

  /// Primitive 6 x 4m wrenches of a grasp. @throws std::out_of_range for a bad index.
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches(const Grasp& grasp) const;

 private:
  PointSet points_;
  ContactModel model_;
  WrenchFrame frame_;
};

/// Computes epsilon of grasps of one problem. Implementations keep scratch space, so an
/// instance is not thread-safe: give each thread its own (clone()).
class GraspEvaluator {
 public:
  virtual ~GraspEvaluator() = default;

  /// Ferrari-Canny epsilon under the problem's metric; 0 if the grasp is not force closure or
  /// repeats an index. @throws std::out_of_range for an index outside the point set.
  virtual double epsilon(const Grasp& grasp) = 0;

  /// An independent evaluator of the same problem, for another thread.
  virtual std::unique_ptr<GraspEvaluator> clone() const = 0;
};

/// The reference evaluator: a Qhull hull per grasp (see qhull_quality.h).
class QhullGraspEvaluator final : public GraspEvaluator {
 public:
  /// @param problem  must outlive the evaluator.
  explicit QhullGraspEvaluator(const GraspProblem& problem) : problem_(problem) {}

  double epsilon(const Grasp& grasp) override { return evaluate(grasp).epsilon; }

  /// The full hull outcome (facet count, degeneracy) of a grasp.
  HullQuality evaluate(const Grasp& grasp);

  std::unique_ptr<GraspEvaluator> clone() const override {
    return std::make_unique<QhullGraspEvaluator>(problem_);
  }

 private:
  const GraspProblem& problem_;
  QhullQuality hull_;
};

}  // namespace graspga
