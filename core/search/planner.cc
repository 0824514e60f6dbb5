#include "core/search/planner.h"

#include <stdexcept>
#include <string>

#include "core/search/search.h"

namespace graspga {

ConstrainedEvaluator::ConstrainedEvaluator(std::unique_ptr<GraspEvaluator> inner,
                                           const HandConstraints& constraints,
                                           const Eigen::Matrix3Xd& positions)
    : inner_(std::move(inner)), constraints_(constraints), positions_(positions) {}

double ConstrainedEvaluator::epsilon(const Grasp& grasp) {
  for (const auto index : grasp) {
    if (index < 0 || index >= positions_.cols()) return inner_->epsilon(grasp);  // it throws
  }
  return pairs_allowed(constraints_, positions_, grasp) ? inner_->epsilon(grasp) : 0.0;
}

std::unique_ptr<GraspEvaluator> ConstrainedEvaluator::clone() const {
  return std::make_unique<ConstrainedEvaluator>(inner_->clone(), constraints_, positions_);
}

SearchResult plan_search(const GraspProblem& problem, const SearchParameters& search,
                         const HandConstraints& constraints, EvaluatorKind kind, Random& rng,
                         const GenerationCallback& on_generation) {
  validate_search_parameters(search);
  validate_hand_constraints(constraints);
  if (!constraints.limits_points() && !constraints.limits_pairs()) {
    const auto evaluator = make_evaluator(problem, kind);
    return run_search(*evaluator, problem.points(), search, rng, on_generation);
  }

  // The search runs on the allowed points, renumbered 0..K-1, in the object's wrench frame.
  const std::vector<std::int32_t> allowed = allowed_points(constraints, problem.points());
  const auto count = static_cast<Eigen::Index>(allowed.size());
  if (count < search.fingers) {
    throw std::invalid_argument("the hand constraints leave " + std::to_string(count) + " of " +
                                std::to_string(problem.size()) + " points; a " +
                                std::to_string(search.fingers) + "-finger grasp needs at least " +
                                std::to_string(search.fingers));
  }
  const bool renumbered = count != problem.size();
  std::unique_ptr<GraspProblem> subset;
  if (renumbered) {
    PointSet points;
    points.positions.resize(3, count);
    points.normals.resize(3, count);
    for (Eigen::Index k = 0; k < count; ++k) {
      points.positions.col(k) =
          problem.points().positions.col(allowed[static_cast<std::size_t>(k)]);
      points.normals.col(k) = problem.points().normals.col(allowed[static_cast<std::size_t>(k)]);
    }
    subset = std::make_unique<GraspProblem>(std::move(points), problem.model(), problem.frame());
  }
  const GraspProblem& searched = renumbered ? *subset : problem;
  std::unique_ptr<GraspEvaluator> evaluator = make_evaluator(searched, kind);
  if (constraints.limits_pairs()) {
    evaluator = std::make_unique<ConstrainedEvaluator>(std::move(evaluator), constraints,
                                                       searched.points().positions);
  }
  // Ascending renumbering keeps ascending order, so canonical grasps stay canonical.
  const auto original = [&](Grasp grasp) {
    if (renumbered) {
      for (auto& index : grasp) index = allowed[static_cast<std::size_t>(index)];
    }
    return grasp;
  };
  GenerationCallback report_original;
  if (on_generation) {
    report_original = [&](const GenerationReport& report) {
      GenerationReport mapped = report;
      mapped.best_grasp = original(report.best_grasp);
      return on_generation(mapped);
    };
  }
  SearchResult result = run_search(*evaluator, searched.points(), search, rng, report_original);
  if (!renumbered) return result;
  for (GenerationReport& report : result.generations)
    report.best_grasp = original(report.best_grasp);
  ForceClosureArchive archive;
  for (const ArchivedGrasp& grasp : result.archive.best(result.archive.size())) {
    archive.add(original(grasp.indices), grasp.epsilon);
  }
  result.archive = std::move(archive);
  return result;
}

}  // namespace graspga
