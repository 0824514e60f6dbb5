#pragma once
/// @file
/// Command line of graspga-optimum: the object and contact-model fields it shares with
/// graspga-offline (from the request-field table, so the same flags sample the same points),
/// and its own options.

#include <string>
#include <vector>

#include "cli/command_line.h"
#include "core/request/plan_parameters.h"

namespace graspga {

/// Options for one exhaustive pass.
struct OptimumOptions {
  std::string object = "duck";  ///< Built-in name or a mesh / point file.
  /// points, seed, friction_half_angle_deg, cone_edges, metric, fingers, threads and evaluator
  /// as the table parses them; the other fields stay at their defaults.
  PlanParameters parameters;
  int top_k = 100;           ///< Best grasps reported.
  bool distribution = true;  ///< false: --no-distribution (no quantiles; the bound prunes).
  std::string json_path;     ///< Empty: no JSON; "-": standard output.
  bool quiet = false;        ///< No progress bar.
  /// --certify: the certifying pass (apps/optimum_certify.h) instead of evaluating every grasp.
  bool certify = false;
  double time_limit_s = 0.0;  ///< --certify's time limit; 0: none.
  bool help = false;
};

/// The request fields graspga-optimum takes, by name.
const std::vector<std::string>& optimum_fields();

/// Parses `--name value` and `--name=value` arguments (argv[0] excluded).
/// @throws UsageError naming the argument.
OptimumOptions parse_optimum_options(const std::vector<std::string>& arguments);

/// The --help text.
std::string optimum_usage();

}  // namespace graspga
