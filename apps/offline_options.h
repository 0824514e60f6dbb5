#pragma once
/// @file
/// Command line of graspga-offline: the request fields it takes (core/request/plan_parameters.h)
/// and its own options (the object, outputs, progress).

#include <string>
#include <vector>

#include "cli/command_line.h"
#include "core/request/plan_parameters.h"

namespace graspga {

/// Options for planning on one object.
struct OfflineOptions {
  std::string object = "duck";  ///< Built-in name or a mesh / point file.
  PlanParameters parameters;    ///< Every request field graspga-offline takes.
  std::string json_path;        ///< Empty: no JSON; "-": standard output.
  std::string points_out_path;  ///< Empty: no PLY export.
  bool quiet = false;           ///< No per-generation progress lines.
  bool help = false;
};

/// Parses `--name value` and `--name=value` arguments (argv[0] excluded).
/// @throws UsageError naming the argument for unknown options, missing or malformed values and
///         values out of range (the table's ranges).
OfflineOptions parse_offline_options(const std::vector<std::string>& arguments);

/// The --help text.
std::string offline_usage();

}  // namespace graspga
