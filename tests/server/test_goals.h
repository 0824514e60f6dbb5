#pragma once
// Objects and goals for the DDS tests: built-in objects sampled exactly as graspga-offline and
// graspga-request sample them, and goals made from them.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "core/common/random.h"
#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/request/plan_parameters.h"
#include "core/search/planner.h"
#include "core/search/search.h"
#include "graspga_client.h"
#include "io/object_source.h"

namespace graspga::testing {

/// A built-in object sampled exactly as graspga-offline and graspga-request sample it.
inline LoadedObject object(const std::string& name, Eigen::Index points, std::uint64_t seed) {
  Random rng(derive_seed(seed, kSamplingStream));
  return load_object(name, points, rng);
}

/// A GA search of `population` x `generations` keeping the 10 best grasps.
inline PlanParameters small_search(std::uint64_t seed, int population = 30, int generations = 8) {
  PlanParameters parameters;
  parameters.search.seed = seed;
  parameters.search.population = population;
  parameters.search.generations = generations;
  parameters.top_k = 10;
  return parameters;
}

/// The goal of an object, with its normals or (send_normals false) without.
inline client::Goal goal_for(const LoadedObject& o, const PlanParameters& parameters,
                             bool send_normals = true) {
  const Eigen::Matrix3Xd none(3, 0);
  return dds::make_goal(o.name, o.source, o.points.positions,
                        send_normals ? o.points.normals : none, parameters);
}

/// The search of `parameters` on `o` in this process, as the server runs it (its default, the
/// fast evaluator), and its `top_k` best grasps.
struct OfflineRun {
  SearchResult search;
  std::vector<GraspRecord> best;
};
inline OfflineRun plan_offline(const LoadedObject& o, const PlanParameters& parameters,
                               std::size_t top_k = 10) {
  const GraspProblem problem(o.points, parameters.contact_model);
  Random rng(parameters.search.seed);
  OfflineRun run{
      plan_search(problem, parameters.search, parameters.hand, EvaluatorKind::kFast, rng), {}};
  run.best = best_grasp_records(run.search.archive, problem.points(), top_k);
  return run;
}

}  // namespace graspga::testing
