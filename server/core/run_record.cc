#include "core/run_record.h"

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

RunRecord make_run_record(const std::string& object_name, const std::string& object_source,
                          const PointSet& points, const WrenchFrame& frame,
                          const PlanParameters& parameters, const SearchResult& result,
                          double elapsed_s) {
  RunRecord record;
  record.object_name = object_name;
  record.object_source = object_source;
  record.num_points = points.size();
  record.frame = frame;
  record.parameters = parameters;
  record.evaluations = result.evaluations;
  record.unique_force_closure = result.archive.size();
  record.final_population_force_closure = result.final_population_force_closure;
  record.stopped = result.stopped;
  record.elapsed_s = elapsed_s;
  record.generations = result.generations;
  record.grasps =
      best_grasp_records(result.archive, points, static_cast<std::size_t>(parameters.top_k));
  return record;
}

}  // namespace graspga
