#include "app/offline_options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>

namespace graspga {

int parse_int_in(const std::string& name, const std::string& value, long lo, long hi) {
  errno = 0;
  char* end = nullptr;
  const long parsed = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE) {
    throw UsageError(name + ": expected an integer, got '" + value + "'");
  }
  if (parsed < lo || parsed > hi) {
    throw UsageError(name + ": " + value + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return static_cast<int>(parsed);
}

namespace {

std::uint64_t parse_seed(const std::string& name, const std::string& value) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long parsed = std::strtoull(value.c_str(), &end, 10);
  if (value.empty() || value[0] == '-' || *end != '\0' || errno == ERANGE) {
    throw UsageError(name + ": expected a non-negative integer, got '" + value + "'");
  }
  return parsed;
}

double parse_real(const std::string& name, const std::string& value) {
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(parsed)) {
    throw UsageError(name + ": expected a finite number, got '" + value + "'");
  }
  return parsed;
}

template <typename Parse>
auto rethrow_as_usage(const std::string& name, Parse parse) {
  try {
    return parse();
  } catch (const std::invalid_argument& error) {
    throw UsageError(name + ": " + error.what());
  }
}

}  // namespace

OfflineOptions parse_offline_options(const std::vector<std::string>& arguments) {
  OfflineOptions o;
  using Setter = std::function<void(const std::string& name, const std::string& value)>;
  const std::map<std::string, Setter> setters = {
      {"--object", [&](auto&, auto& v) { o.object = v; }},
      {"--points", [&](auto& n, auto& v) { o.points = parse_int_in(n, v, 4, 100000000); }},
      {"--seed", [&](auto& n, auto& v) { o.search.seed = parse_seed(n, v); }},
      {"--method",
       [&](auto& n, auto& v) {
         o.search.method = rethrow_as_usage(n, [&] { return parse_search_method(v); });
       }},
      {"--population",
       [&](auto& n, auto& v) { o.search.population = parse_int_in(n, v, 2, 1000000); }},
      {"--generations",
       [&](auto& n, auto& v) { o.search.generations = parse_int_in(n, v, 1, 1000000); }},
      {"--crossover", [&](auto& n, auto& v) { o.search.crossover_probability = parse_real(n, v); }},
      {"--mutation", [&](auto& n, auto& v) { o.search.mutation_probability = parse_real(n, v); }},
      {"--selection",
       [&](auto& n, auto& v) {
         o.search.selection = rethrow_as_usage(n, [&] { return parse_selection_scheme(v); });
       }},
      {"--mutation-scheme",
       [&](auto& n, auto& v) {
         o.search.mutation = rethrow_as_usage(n, [&] { return parse_mutation_scheme(v); });
       }},
      {"--half-angle",
       [&](auto& n, auto& v) { o.contact_model.friction_half_angle_deg = parse_real(n, v); }},
      {"--cone-edges",
       [&](auto& n, auto& v) { o.contact_model.cone_edges = parse_int_in(n, v, 3, 64); }},
      {"--metric",
       [&](auto& n, auto& v) {
         o.contact_model.metric = rethrow_as_usage(n, [&] { return parse_quality_metric(v); });
       }},
      {"--top-k",
       [&](auto& n, auto& v) {
         o.top_k = static_cast<std::size_t>(parse_int_in(n, v, 0, 1000000));
       }},
      {"--evaluator",
       [&](auto& n, auto& v) {
         o.evaluator = rethrow_as_usage(n, [&] { return parse_evaluator_kind(v); });
       }},
      {"--threads", [&](auto& n, auto& v) { o.search.threads = parse_int_in(n, v, 0, 1024); }},
      {"--json", [&](auto&, auto& v) { o.json_path = v; }},
      {"--points-out", [&](auto&, auto& v) { o.points_out_path = v; }},
  };

  for (std::size_t i = 0; i < arguments.size(); ++i) {
    std::string name = arguments[i];
    if (name == "--help" || name == "-h") {
      o.help = true;
      continue;
    }
    if (name == "--quiet" || name == "-q") {
      o.quiet = true;
      continue;
    }
    std::string value;
    bool has_value = false;
    if (const auto eq = name.find('='); name.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const auto setter = setters.find(name);
    if (setter == setters.end()) throw UsageError("unknown argument '" + name + "' (see --help)");
    if (!has_value) {
      if (i + 1 >= arguments.size()) throw UsageError(name + ": missing value");
      value = arguments[++i];
    }
    setter->second(name, value);
  }

  if (!(o.search.crossover_probability >= 0.0 && o.search.crossover_probability <= 1.0)) {
    throw UsageError("--crossover: " + std::to_string(o.search.crossover_probability) +
                     " is outside [0, 1]");
  }
  if (!(o.search.mutation_probability >= 0.0 && o.search.mutation_probability <= 1.0)) {
    throw UsageError("--mutation: " + std::to_string(o.search.mutation_probability) +
                     " is outside [0, 1]");
  }
  if (!(o.contact_model.friction_half_angle_deg > 0.0 &&
        o.contact_model.friction_half_angle_deg < 90.0)) {
    throw UsageError("--half-angle: " + std::to_string(o.contact_model.friction_half_angle_deg) +
                     " is outside (0, 90) degrees");
  }
  return o;
}

std::string offline_usage() {
  return R"(Usage: graspga-offline [options]

Plans 4-finger frictional force-closure grasps on an object's surface points with the genetic
algorithm of Sangkhavijit, Niparnan and Chongstitvatana (or random search), ranked by the
Ferrari-Canny epsilon. Progress goes to stderr, one line per generation.

Object
  --object NAME|PATH   duck, ellipsoid42, torus, a mesh file (OBJ, STL, PLY, DAE, glTF, ...) or a
                       point file (PLY or text "x y z [nx ny nz]"); default duck
  --points N           surface samples for meshes and built-ins (default 1200)
  --points-out FILE    write the sampled points and inward normals as PLY
Contact model
  --half-angle DEG     friction cone half-angle, mu = tan(DEG) (default 10)
  --cone-edges M       pyramid edges per contact, 3..64 (default 8; the paper's pyramid is 4)
  --metric l1|linf     Ferrari-Canny metric (default l1)
Search
  --method ga|random|explore   the paper's genetic algorithm (default), random search, or the
                       archive-driven neighbourhood search for many distinct grasps
                       (docs/search.md)
  --seed S             seed of sampling and search (default 1)
  --population N       population size, >= 2 (default 100)
  --generations N      generations, >= 1 (default 100)
  --crossover P        one-point crossover probability (default 0.9)
  --mutation P         flip mutation probability (default 0.48)
  --selection paper|rank|tournament   parent selection (default paper: GAlib's rank selector)
  --mutation-scheme galib|gene   GAlib's flip mutator (default: ceil(4 P) genes) or each gene
                       with probability P
  --threads N          evaluation threads, 0 = every core (default); results do not change
  --evaluator fast|qhull  exact fast evaluator (default) or the Qhull reference
Output
  --top-k K            best distinct force-closure grasps reported (default 20)
  --json FILE          write the graspga.run/1 record ("-": standard output)
  --quiet, -q          no per-generation progress
  --help, -h           this text
)";
}

}  // namespace graspga
