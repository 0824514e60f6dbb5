#pragma once
/// @file
/// The `graspga.run/1` JSON record of a search run: written by graspga-offline and
/// graspga-request, and the schema the Python front and the viewer use (docs/run-schema.md).

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/contact_model.h"
#include "core/point_set.h"
#include "core/search.h"

namespace graspga {

/// Schema identifier written in every record.
inline constexpr const char* kRunSchema = "graspga.run/1";

/// A reported grasp with its contacts copied from the point set.
struct GraspRecord {
  Grasp indices{};
  std::array<Eigen::Vector3d, 4> contacts;
  std::array<Eigen::Vector3d, 4> normals;
  double epsilon = 0.0;
};

/// Everything a run record holds, independent of where the run happened.
struct RunRecord {
  std::string object_name;
  std::string object_source;
  Eigen::Index num_points = 0;
  WrenchFrame frame;
  ContactModel contact_model;
  SearchParameters search;
  std::int64_t evaluations = 0;
  std::size_t unique_force_closure = 0;
  std::size_t final_population_force_closure = 0;
  bool stopped = false;
  double elapsed_s = 0.0;
  std::vector<GenerationReport> generations;
  std::vector<GraspRecord> grasps;  ///< Best first.
};

/// A grasp with its contacts and normals looked up in `points`.
GraspRecord grasp_record(const PointSet& points, const Grasp& grasp, double epsilon);

/// The best `top_k` grasps of an archive with their contacts looked up in `points`.
std::vector<GraspRecord> best_grasp_records(const ForceClosureArchive& archive,
                                            const PointSet& points, std::size_t top_k);

/// A record of a finished search on `points` (grasps: the archive's best top_k).
RunRecord make_run_record(const std::string& object_name, const std::string& object_source,
                          const PointSet& points, const WrenchFrame& frame,
                          const ContactModel& model, const SearchParameters& search,
                          const SearchResult& result, double elapsed_s, std::size_t top_k);

/// The record as `graspga.run/1` JSON.
nlohmann::json run_to_json(const RunRecord& record);

/// Writes the record to `path` ("-" for standard output), 2-space indented.
/// @throws std::runtime_error if the file cannot be written.
void write_run_json(const RunRecord& record, const std::string& path);

}  // namespace graspga
