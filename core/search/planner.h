#pragma once
/// @file
/// plan_search(): one planning request's search on a problem, under its hand and scene
/// constraints. graspga-offline, the server and Python's plan_offline all plan through it, so a
/// seed gives the same run everywhere.

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/hand_constraints.h"
#include "core/search/search_types.h"

namespace graspga {

/// Runs `search` on the problem's points that the constraints allow (hand_constraints.h): the
/// search draws its genes from those points only, and a grasp that breaks a pairwise limit has
/// fitness 0, so it is never archived or reported. Epsilon keeps the whole object's wrench
/// frame. Every index in the result and in the reports (best_grasp) is one of the problem's.
/// Without constraints this is run_search() on a `kind` evaluator of the problem, to the bit.
/// A feasible set without any force-closure grasp gives an empty archive, never a hang.
/// @throws std::invalid_argument for invalid search parameters or constraints, or when the
///         constraints leave fewer points than search.fingers ("the hand constraints leave 2 of
///         1200 points; a 3-finger grasp needs at least 3").
SearchResult plan_search(const GraspProblem& problem, const SearchParameters& search,
                         const HandConstraints& constraints, EvaluatorKind kind, Random& rng,
                         const GenerationCallback& on_generation = {});

/// An evaluator that gives 0 to grasps breaking the constraints' pairwise limits, and the inner
/// evaluator's epsilon to the others.
class ConstrainedEvaluator final : public GraspEvaluator {
 public:
  /// @param inner, positions  must outlive the evaluator (positions: of the inner's problem).
  ConstrainedEvaluator(std::unique_ptr<GraspEvaluator> inner, const HandConstraints& constraints,
                       const Eigen::Matrix3Xd& positions);
  double epsilon(const Grasp& grasp) override;
  std::unique_ptr<GraspEvaluator> clone() const override;

 private:
  std::unique_ptr<GraspEvaluator> inner_;
  const HandConstraints& constraints_;
  const Eigen::Matrix3Xd& positions_;
};

}  // namespace graspga
