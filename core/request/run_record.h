#pragma once
/// @file
/// The record of one search run, independent of where it ran (offline, on a server, in Python)
/// and of how it is stored: io/run_json.h writes it as `graspga.run/1` JSON (docs/run-schema.md).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/archive.h"
#include "core/contact_model.h"
#include "core/grasp_measures.h"
#include "core/grasp_pose.h"
#include "core/plan_parameters.h"
#include "core/point_set.h"
#include "core/search_types.h"

namespace graspga {

/// A reported grasp with its contacts copied from the point set, and its pose.
struct GraspRecord {
  Grasp indices{};
  std::vector<Eigen::Vector3d> contacts;  ///< One per finger, in the order of `indices`.
  std::vector<Eigen::Vector3d> normals;   ///< Unit, inward.
  double epsilon = 0.0;
  GraspPose pose;          ///< grasp_pose() of the contacts, in the object's frame and unit.
  GraspMeasures measures;  ///< Those the request asked for (grasp_measures.h).
};

/// Everything a run record holds.
struct RunRecord {
  std::string object_name;
  std::string object_source;
  Eigen::Index num_points = 0;
  WrenchFrame frame;
  PlanParameters parameters;  ///< What was asked (its wire fields are the record's).
  std::int64_t evaluations = 0;
  std::size_t unique_force_closure = 0;
  std::size_t final_population_force_closure = 0;
  bool stopped = false;
  double elapsed_s = 0.0;
  std::vector<GenerationReport> generations;
  std::vector<GraspRecord> grasps;  ///< Best first.
};

/// A grasp with its contacts and normals looked up in `points`, and its pose.
GraspRecord grasp_record(const PointSet& points, const Grasp& grasp, double epsilon);

/// The best `top_k` grasps of an archive with their contacts looked up in `points`.
std::vector<GraspRecord> best_grasp_records(const ForceClosureArchive& archive,
                                            const PointSet& points, std::size_t top_k);

/// Computes the measures parameters.measures asks for on each record (robust samples seeded
/// from parameters.search.seed, on their own stream) and orders the records by
/// parameters.measures.sort_by, best first (ties: by epsilon, then as before).
/// @throws std::invalid_argument for invalid measure parameters.
void measure_and_sort(std::vector<GraspRecord>& grasps, const GraspProblem& problem,
                      const PlanParameters& parameters);

/// A record of a finished search on the problem's points: grasps are the archive's best
/// parameters.top_k, measured and sorted by measure_and_sort().
RunRecord make_run_record(const std::string& object_name, const std::string& object_source,
                          const GraspProblem& problem, const PlanParameters& parameters,
                          const SearchResult& result, double elapsed_s);

}  // namespace graspga
