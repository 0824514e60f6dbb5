#pragma once
/// @file
/// The record of one search run, independent of where it ran (offline, on a server, in Python)
/// and of how it is stored: io/run_json.h writes it as `graspga.run/1` JSON (docs/run-schema.md).

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/grasp_pose.h"
#include "core/geometry/point_set.h"
#include "core/quality/contact_model.h"
#include "core/quality/grasp_measures.h"
#include "core/request/hand_configuration.h"
#include "core/request/plan_parameters.h"
#include "core/search/archive.h"
#include "core/search/search_types.h"

namespace graspga {

/// A reported grasp with its contacts copied from the point set, and its pose.
struct GraspRecord {
  Grasp indices{};
  std::vector<Eigen::Vector3d> contacts;  ///< One per finger, in the order of `indices`.
  std::vector<Eigen::Vector3d> normals;   ///< Unit, inward.
  double epsilon = 0.0;
  GraspPose pose;          ///< grasp_pose() of the contacts, in the object's frame and unit.
  GraspMeasures measures;  ///< Those the request asked for (grasp_measures.h).
  std::optional<HandConfiguration> hand;  ///< With a hand: its configuration at the grasp.
};

/// How many of the best grasps a hand was tried on and how many it fitted.
struct HandFitCounts {
  std::string hand;
  std::int64_t tried = 0;
  std::int64_t fitted = 0;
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
  std::vector<GraspRecord> grasps;         ///< Best first.
  double object_scale = 1.0;               ///< The factor the object's coordinates were scaled by.
  std::optional<HandFitCounts> hand_fits;  ///< With a hand.
};

/// The candidates a hand is tried on when a request says 0 (a ROS 2 client's default).
inline constexpr std::int64_t kDefaultHandCandidates = 300;

/// Fits a robot hand to a grasp (hand/fitting implements it): its configuration, or nullopt.
using HandFit = std::function<std::optional<HandConfiguration>(const GraspRecord&)>;

/// A grasp with its contacts and normals looked up in `points`, and its pose.
GraspRecord grasp_record(const PointSet& points, const Grasp& grasp, double epsilon);

/// The best `top_k` grasps of an archive with their contacts looked up in `points`.
std::vector<GraspRecord> best_grasp_records(const ForceClosureArchive& archive,
                                            const PointSet& points, std::size_t top_k);

/// Computes the measures parameters.measures asks for on each record (robust samples seeded
/// from parameters.search.seed, on their own stream) and orders the records by
/// parameters.measures.sort_by, best first (ties: by epsilon, then as before).
/// @throws std::invalid_argument for invalid measure parameters.
/// `keep_going` is asked before each grasp's measure (measure_grasps()); the order is then that
/// of the measures taken. @return false if the measures were stopped.
bool measure_and_sort(std::vector<GraspRecord>& grasps, const GraspProblem& problem,
                      const PlanParameters& parameters, const KeepMeasuring& keep_going = {});

/// A record of a finished search on the problem's points: grasps are the archive's best
/// parameters.top_k, measured and sorted by measure_and_sort(); `stopped` is also set when
/// `keep_going` stopped the measures. With `fit_hand` (named `hand`), the hand is tried on the
/// archive's best parameters.hand_candidates grasps in order, and the first top_k it fits are
/// the grasps, each with its configuration; hand_fits counts them.
RunRecord make_run_record(const std::string& object_name, const std::string& object_source,
                          const GraspProblem& problem, const PlanParameters& parameters,
                          const SearchResult& result, double elapsed_s,
                          const KeepMeasuring& keep_going = {}, const HandFit& fit_hand = {},
                          const std::string& hand = "");

}  // namespace graspga
