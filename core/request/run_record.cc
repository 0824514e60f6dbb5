#include "core/request/run_record.h"

#include <algorithm>

#include "core/common/random.h"

namespace graspga {

GraspRecord grasp_record(const PointSet& points, const Grasp& grasp, double epsilon) {
  GraspRecord record;
  record.indices = grasp;
  record.epsilon = epsilon;
  for (const auto index : grasp) {
    record.contacts.push_back(points.positions.col(index));
    record.normals.push_back(points.normals.col(index));
  }
  record.pose = grasp_pose(record.contacts, record.normals);
  return record;
}

std::vector<GraspRecord> best_grasp_records(const ForceClosureArchive& archive,
                                            const PointSet& points, std::size_t top_k) {
  std::vector<GraspRecord> records;
  for (const ArchivedGrasp& grasp : archive.best(top_k)) {
    records.push_back(grasp_record(points, grasp.indices, grasp.epsilon));
  }
  return records;
}

bool measure_and_sort(std::vector<GraspRecord>& grasps, const GraspProblem& problem,
                      const PlanParameters& parameters, const KeepMeasuring& keep_going) {
  bool stopped = false;
  const KeepMeasuring watched = [&] {
    if (!keep_going || keep_going()) return true;
    stopped = true;
    return false;
  };
  const MeasureParameters& asked = parameters.measures;
  std::vector<Grasp> indices;
  for (const GraspRecord& grasp : grasps) indices.push_back(grasp.indices);
  const auto measures = measure_grasps(problem, indices, asked, parameters.evaluator,
                                       derive_seed(parameters.search.seed, kRobustStream), watched);
  for (std::size_t i = 0; i < grasps.size(); ++i) grasps[i].measures = measures[i];
  const auto key = [&](const GraspRecord& g) {
    switch (asked.sort_by) {
      case GraspSortKey::kVolume:
        return g.measures.volume.value_or(0.0);
      case GraspSortKey::kRobustMean:
        return g.measures.robust_mean.value_or(0.0);
      case GraspSortKey::kRobustP10:
        return g.measures.robust_p10.value_or(0.0);
      case GraspSortKey::kEpsilon:
        break;
    }
    return g.epsilon;
  };
  if (asked.sort_by != GraspSortKey::kEpsilon) {
    std::stable_sort(grasps.begin(), grasps.end(), [&](const GraspRecord& a, const GraspRecord& b) {
      const double ka = key(a), kb = key(b);
      return ka != kb ? ka > kb : a.epsilon > b.epsilon;
    });
  }
  return !stopped;
}

RunRecord make_run_record(const std::string& object_name, const std::string& object_source,
                          const GraspProblem& problem, const PlanParameters& parameters,
                          const SearchResult& result, double elapsed_s,
                          const KeepMeasuring& keep_going, const HandFit& fit_hand,
                          const std::string& hand) {
  const PointSet& points = problem.points();
  RunRecord record;
  record.object_name = object_name;
  record.object_source = object_source;
  record.num_points = points.size();
  record.frame = problem.frame();
  record.parameters = parameters;
  record.evaluations = result.evaluations;
  record.unique_force_closure = result.archive.size();
  record.final_population_force_closure = result.final_population_force_closure;
  record.stopped = result.stopped;
  record.elapsed_s = elapsed_s;
  record.generations = result.generations;
  if (fit_hand) {
    HandFitCounts counts{hand, 0, 0};
    const auto top_k = static_cast<std::size_t>(parameters.top_k);
    for (GraspRecord& grasp : best_grasp_records(
             result.archive, points,
             static_cast<std::size_t>(parameters.hand_candidates > 0 ? parameters.hand_candidates
                                                                     : kDefaultHandCandidates))) {
      if (record.grasps.size() >= top_k || (keep_going && !keep_going())) break;
      ++counts.tried;
      grasp.hand = fit_hand(grasp);
      if (grasp.hand) record.grasps.push_back(std::move(grasp));
    }
    counts.fitted = static_cast<std::int64_t>(record.grasps.size());
    record.hand_fits = counts;
  } else {
    record.grasps =
        best_grasp_records(result.archive, points, static_cast<std::size_t>(parameters.top_k));
  }
  if (!measure_and_sort(record.grasps, problem, parameters, keep_going)) record.stopped = true;
  return record;
}

}  // namespace graspga
