#pragma once
/// @file
/// Command line of graspga-offline (and, later, of the programs that share its options).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/contact_model.h"
#include "core/evaluator_factory.h"
#include "core/search.h"

namespace graspga {

/// A bad command line; the message names the argument. Programs exit with status 2.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// An integer option value within [lo, hi] (lo and hi must fit an int).
/// @throws UsageError "NAME: expected an integer, got 'VALUE'" or "NAME: VALUE is outside [LO,
/// HI]".
int parse_int_in(const std::string& name, const std::string& value, long lo, long hi);

/// Options for planning on one object.
struct OfflineOptions {
  std::string object = "duck";  ///< Built-in name or a mesh / point file.
  long points = 1200;           ///< Surface samples for meshes and built-ins.
  ContactModel contact_model;
  SearchParameters search = [] {
    SearchParameters defaults;
    defaults.threads = 0;  // every core: the offline tool has the machine to itself
    return defaults;
  }();
  EvaluatorKind evaluator = EvaluatorKind::kFast;
  std::size_t top_k = 20;
  std::string json_path;        ///< Empty: no JSON; "-": standard output.
  std::string points_out_path;  ///< Empty: no PLY export.
  bool quiet = false;           ///< No per-generation progress lines.
  bool help = false;
};

/// Parses `--name value` and `--name=value` arguments (argv[0] excluded).
/// @throws UsageError naming the argument for unknown options, missing or malformed values and
///         values out of range (checked with the core's own validators).
OfflineOptions parse_offline_options(const std::vector<std::string>& arguments);

/// The --help text.
std::string offline_usage();

}  // namespace graspga
