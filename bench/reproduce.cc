// graspga-reproduce: the paper's experiment (Sangkhavijit, Niparnan, Chongstitvatana, section IV)
// and its sensitivity to what the paper leaves open. Every cell (object x resolution x method)
// is repeated with distinct seeds; GA, random search and explore share each repetition's point
// set (a paired design). Writes <out>/meta.json and <out>/runs.jsonl (one line per search run);
// bench/reproduce_report.py turns them into the tables and figures of docs/reproduction.md.

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "apps/offline_options.h"
#include "core/quality/evaluator_factory.h"
#include "core/search/search.h"
#include "core/search/search_progress.h"
#include "io/object_source.h"

namespace graspga {
namespace {

using Clock = std::chrono::steady_clock;

/// One way of running the experiment; "paper" is the paper's reading, the others change one
/// assumption each.
struct Variant {
  std::string name;
  std::string description;
  bool fixed_point_set = false;  ///< One point set per cell, shared by all repetitions.
  bool sensitivity = false;      ///< Run at the sensitivity repetition count.
  bool table1 = false;           ///< 1200 points and 101,000 evaluations, run one at a time.
  std::vector<SearchMethod> methods{SearchMethod::kGeneticAlgorithm, SearchMethod::kRandomSearch};
  std::function<void(SearchParameters&, ContactModel&)> configure = [](auto&, auto&) {};
  enum class Geometry { kAsBuilt, kRotated, kUnscaledTorque, kUnscaledTorqueMillimetres };
  Geometry geometry = Geometry::kAsBuilt;
};

/// A sensitivity variant: the paper's setting with one assumption changed.
Variant sensitivity_variant(std::string name, std::string description,
                            std::function<void(SearchParameters&, ContactModel&)> configure,
                            Variant::Geometry geometry = Variant::Geometry::kAsBuilt) {
  Variant v{std::move(name), std::move(description)};
  v.sensitivity = true;
  if (configure) v.configure = std::move(configure);
  v.geometry = geometry;
  return v;
}

std::vector<Variant> all_variants() {
  using Geometry = Variant::Geometry;
  const std::vector<SearchMethod> three{SearchMethod::kGeneticAlgorithm,
                                        SearchMethod::kRandomSearch, SearchMethod::kExplore};
  std::vector<Variant> v;
  v.push_back({"paper",
               "the paper's reading: point set redrawn per repetition, 4-edge pyramid, half-angle "
               "10 deg, population 100, 100 generations, GAlib selection and mutation",
               false, false, false, three});
  v.push_back({"fixed_set", "as paper, but one point set per cell shared by every repetition", true,
               false, false, three});
  v.push_back(sensitivity_variant("rank_selection",
                                  "selection proportional to rank instead of GAlib's best-rank",
                                  [](SearchParameters& s, ContactModel&) {
                                    s.selection = SelectionScheme::kRankProportional;
                                  }));
  v.push_back(sensitivity_variant(
      "per_gene_mutation",
      "each gene mutated with probability 0.48 instead of GAlib's 2 genes per child",
      [](SearchParameters& s, ContactModel&) { s.mutation = MutationScheme::kPerGene; }));
  v.push_back(sensitivity_variant("textbook_ga",
                                  "rank-proportional selection and per-gene mutation together",
                                  [](SearchParameters& s, ContactModel&) {
                                    s.selection = SelectionScheme::kRankProportional;
                                    s.mutation = MutationScheme::kPerGene;
                                  }));
  v.push_back(sensitivity_variant("cone_m8", "8-edge friction pyramids instead of 4",
                                  [](SearchParameters&, ContactModel& c) { c.cone_edges = 8; }));
  v.push_back(sensitivity_variant(
      "rotated_object",
      "object randomly rotated per repetition: every pyramid turns about its normal", {},
      Geometry::kRotated));
  v.push_back(sensitivity_variant(
      "unscaled_torque", "torques not normalized (scale 1), objects in metres: torques small", {},
      Geometry::kUnscaledTorque));
  v.push_back(
      sensitivity_variant("unscaled_torque_mm",
                          "torques not normalized (scale 1), objects in millimetres: torques large",
                          {}, Geometry::kUnscaledTorqueMillimetres));
  v.push_back(sensitivity_variant(
      "budget_10000",
      "population x generations = 10,000 evaluations (99 generations after the initial "
      "population) instead of 10,100",
      [](SearchParameters& s, ContactModel&) { s.generations = 99; }));
  Variant table1{"table1",
                 "Table I workload: 1200 points, 101,000 evaluations (1009 generations), one run "
                 "at a time on one thread"};
  table1.table1 = true;
  table1.methods = three;
  table1.configure = [](SearchParameters& s, ContactModel&) { s.generations = 1009; };
  v.push_back(table1);
  return v;
}

struct Options {
  std::filesystem::path out;
  bool quick = false;
  int repetitions = 100;
  int sensitivity_repetitions = 30;
  int table1_repetitions = 3;
  int threads = 0;
  std::vector<std::string> variants;  // empty: all
  std::vector<std::string> objects{"ellipsoid42", "torus", "duck"};
  std::vector<int> resolutions{400, 800, 1200};
};

/// One repetition of one cell: a point set and every method of the variant on it.
struct Task {
  const Variant* variant;
  std::string object;
  int points;
  int repetition;
};

std::uint64_t mix(std::uint64_t h, std::uint64_t value) {
  h ^= value + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return derive_seed(h, 7);
}

std::uint64_t name_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// The seed of one repetition of a cell: by object, resolution and repetition (and the Table I
/// budget), the same in every variant, so a variant differs from "paper" only in what it changes.
std::uint64_t repetition_seed(const Task& task, int repetition) {
  std::uint64_t h = mix(name_hash(task.object), static_cast<std::uint64_t>(task.points));
  h = mix(h, static_cast<std::uint64_t>(repetition + 1));
  if (task.variant->table1) h = mix(h, 1009);
  return h;
}

/// The point set's seed: fixed sets take one (repetition -1) for all their repetitions.
std::uint64_t sampling_seed(const Task& task) {
  return repetition_seed(task, task.variant->fixed_point_set ? -1 : task.repetition);
}

/// The search's seed: by repetition and method (so fixed sets' repetitions differ in it only).
std::uint64_t search_seed(const Task& task, SearchMethod method) {
  return mix(repetition_seed(task, task.repetition), 100 + static_cast<std::uint64_t>(method));
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> run_task(const Task& task) {
  const Variant& variant = *task.variant;
  Random sampling(sampling_seed(task));
  LoadedObject object = load_object(task.object, task.points, sampling);
  PointSet points = object.points;
  WrenchFrame frame = make_wrench_frame(points.positions);
  bool explicit_frame = false;
  switch (variant.geometry) {
    case Variant::Geometry::kAsBuilt:
      break;
    case Variant::Geometry::kRotated: {
      // A uniform rotation (normalized Gaussian quaternion) from the repetition's stream.
      Random rotation_rng(derive_seed(sampling_seed(task), 11));
      Eigen::Vector4d q;
      for (int i = 0; i < 4; ++i) {
        double u1 = rotation_rng.uniform01();
        const double u2 = rotation_rng.uniform01();
        if (u1 <= 0.0) u1 = 0x1.0p-53;
        q(i) = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      }
      q.normalize();
      const Eigen::Matrix3d r = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
      points.positions = r * points.positions;
      points.normals = r * points.normals;
      break;
    }
    case Variant::Geometry::kUnscaledTorque:
      frame.torque_scale = 1.0;
      explicit_frame = true;
      break;
    case Variant::Geometry::kUnscaledTorqueMillimetres:
      points.positions *= 1000.0;
      frame = make_wrench_frame(points.positions);
      frame.torque_scale = 1.0;
      explicit_frame = true;
      break;
  }

  std::vector<std::string> lines;
  for (std::size_t m = 0; m < variant.methods.size(); ++m) {
    SearchParameters search;
    ContactModel model;
    model.cone_edges = 4;  // the paper's pyramid
    model.friction_half_angle_deg = 10.0;
    search.method = variant.methods[m];
    search.threads = 1;
    variant.configure(search, model);
    search.seed = search_seed(task, search.method);

    const auto start = Clock::now();
    const GraspProblem problem =
        explicit_frame ? GraspProblem(points, model, frame) : GraspProblem(points, model);
    const auto evaluator = make_evaluator(problem, EvaluatorKind::kFast);
    Random rng(search.seed);
    const SearchResult result = run_search(*evaluator, problem.points(), search, rng);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

    const auto all = result.archive.best(result.archive.size());
    double sum = 0.0;
    for (const auto& grasp : all) sum += grasp.epsilon;
    const double average = all.empty() ? 0.0 : sum / static_cast<double>(all.size());
    const double best = all.empty() ? 0.0 : all.front().epsilon;
    std::vector<bool> used(static_cast<std::size_t>(problem.size()), false);
    std::size_t contact_points = 0;
    for (const auto& grasp : all) {
      for (const auto index : grasp.indices) {
        contact_points += !used[static_cast<std::size_t>(index)];
        used[static_cast<std::size_t>(index)] = true;
      }
    }

    std::ostringstream line;
    line << "{\"variant\": " << json_string(variant.name)
         << ", \"object\": " << json_string(task.object) << ", \"points\": " << task.points
         << ", \"method\": " << json_string(to_string(search.method))
         << ", \"repetition\": " << task.repetition << ", \"seed\": " << search.seed
         << ", \"sampling_seed\": " << sampling_seed(task)
         << ", \"evaluations\": " << result.evaluations
         << ", \"distinct_evaluations\": " << result.distinct_evaluations
         << ", \"unique_force_closure\": " << result.archive.size()
         << ", \"average_epsilon\": " << json_number(average)
         << ", \"best_epsilon\": " << json_number(best)
         << ", \"final_population_force_closure\": " << result.final_population_force_closure
         << ", \"contact_points\": " << contact_points << ", \"seconds\": " << json_number(seconds)
         << ", \"unique_by_generation\": [";
    for (std::size_t g = 0; g < result.generations.size(); ++g) {
      line << (g ? ", " : "") << result.generations[g].unique_force_closure;
    }
    line << "], \"best_by_generation\": [";
    for (std::size_t g = 0; g < result.generations.size(); ++g) {
      line << (g ? ", " : "") << json_number(result.generations[g].best_epsilon);
    }
    line << "]}";
    lines.push_back(line.str());
  }
  return lines;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

const char* kHelp = R"(Usage: graspga-reproduce --out DIR [options]

Runs the paper's experiment: 3 objects x 3 resolutions x GA / random search (plus explore), each
repetition on a freshly sampled point set, and the sensitivity variants. Writes DIR/meta.json and
DIR/runs.jsonl; bench/reproduce_report.py DIR makes the tables and figures.

  --out DIR                    output directory (created)
  --quick                      smoke test: 2 repetitions, 2 for sensitivity, 1 for Table I
  --repetitions N              repetitions of the paper and fixed_set variants (default 100)
  --sensitivity-repetitions N  repetitions of each sensitivity variant (default 30)
  --table1-repetitions N       repetitions of the Table I workload (default 3)
  --variants A,B,...           run only these variants (default all)
  --threads N                  runs in parallel, 0 = every core (default); each run is single
                               threaded; the Table I runs always go one at a time
  --help                       this text
)";

Options parse_options(int argc, char** argv) {
  Options o;
  bool repetitions_set = false, sensitivity_set = false, table1_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string name = argv[i];
    if (name == "--help" || name == "-h") {
      std::cout << kHelp;
      std::exit(0);
    }
    if (name == "--quick") {
      o.quick = true;
      continue;
    }
    if (i + 1 >= argc) throw UsageError("missing value after " + name);
    const std::string value = argv[++i];
    if (name == "--out") {
      o.out = value;
    } else if (name == "--repetitions") {
      o.repetitions = parse_int_in(name, value, 1, 100000);
      repetitions_set = true;
    } else if (name == "--sensitivity-repetitions") {
      o.sensitivity_repetitions = parse_int_in(name, value, 1, 100000);
      sensitivity_set = true;
    } else if (name == "--table1-repetitions") {
      o.table1_repetitions = parse_int_in(name, value, 1, 1000);
      table1_set = true;
    } else if (name == "--threads") {
      o.threads = parse_int_in(name, value, 0, 1024);
    } else if (name == "--variants") {
      o.variants = split(value);
    } else {
      throw UsageError("unknown option " + name);
    }
  }
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (o.quick) {
    if (!repetitions_set) o.repetitions = 2;
    if (!sensitivity_set) o.sensitivity_repetitions = 2;
    if (!table1_set) o.table1_repetitions = 1;
  }
  const auto known = all_variants();
  for (const auto& name : o.variants) {
    bool found = false;
    std::string names;
    for (const auto& v : known) {
      found = found || v.name == name;
      names += (names.empty() ? "" : ", ") + v.name;
    }
    if (!found) throw UsageError("unknown variant '" + name + "' (expected one of " + names + ")");
  }
  return o;
}

std::string today() {
  const std::time_t now = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d", std::gmtime(&now));
  return buffer;
}

std::string machine() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

int run(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  std::vector<Variant> variants;
  for (auto& v : all_variants()) {
    if (options.variants.empty() || std::find(options.variants.begin(), options.variants.end(),
                                              v.name) != options.variants.end()) {
      variants.push_back(v);
    }
  }
  std::vector<Task> parallel, sequential;
  for (const auto& variant : variants) {
    const int repetitions = variant.table1        ? options.table1_repetitions
                            : variant.sensitivity ? options.sensitivity_repetitions
                                                  : options.repetitions;
    for (const auto& object : options.objects) {
      for (int points : options.resolutions) {
        if (variant.table1 && points != 1200) continue;
        for (int r = 0; r < repetitions; ++r) {
          (variant.table1 ? sequential : parallel).push_back({&variant, object, points, r});
        }
      }
    }
  }

  std::filesystem::create_directories(options.out);
  std::vector<std::vector<std::string>> lines(parallel.size() + sequential.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::string failure;
  std::mutex failure_mutex;
  const auto started = Clock::now();
  const std::size_t total = lines.size();
  const auto progress = [&] {
    const std::size_t d = ++done;
    if (d % 50 == 0 || d == total) {
      std::fprintf(stderr, "\r%zu / %zu repetitions, %.0f s", d, total,
                   std::chrono::duration<double>(Clock::now() - started).count());
    }
  };
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next++;
      if (i >= parallel.size() || failed) return;
      try {
        lines[i] = run_task(parallel[i]);
      } catch (const std::exception& error) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        failed = true;
        failure = error.what();
      }
      progress();
    }
  };
  const int threads = resolve_threads(options.threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failed) throw std::runtime_error(failure);
  for (std::size_t i = 0; i < sequential.size(); ++i) {
    lines[parallel.size() + i] = run_task(sequential[i]);
    progress();
  }
  std::fprintf(stderr, "\n");

  {
    std::ofstream runs(options.out / "runs.jsonl");
    for (const auto& task_lines : lines) {
      for (const auto& line : task_lines) runs << line << "\n";
    }
    if (!runs) throw std::runtime_error("cannot write " + (options.out / "runs.jsonl").string());
  }
  std::ofstream meta(options.out / "meta.json");
  meta << "{\"format\": \"graspga.reproduce/1\", \"mode\": "
       << (options.quick ? "\"quick\"" : "\"full\"") << ", \"repetitions\": " << options.repetitions
       << ", \"sensitivity_repetitions\": " << options.sensitivity_repetitions
       << ", \"table1_repetitions\": " << options.table1_repetitions
       << ", \"date\": " << json_string(today()) << ", \"machine\": " << json_string(machine())
       << ", \"variants\": {";
  for (std::size_t i = 0; i < variants.size(); ++i) {
    meta << (i ? ", " : "") << json_string(variants[i].name) << ": "
         << json_string(variants[i].description);
  }
  meta << "}, \"objects\": [";
  for (std::size_t i = 0; i < options.objects.size(); ++i) {
    meta << (i ? ", " : "") << json_string(options.objects[i]);
  }
  meta << "], \"resolutions\": [";
  for (std::size_t i = 0; i < options.resolutions.size(); ++i) {
    meta << (i ? ", " : "") << options.resolutions[i];
  }
  meta << "], \"methods\": [\"ga\", \"random\", \"explore\"]}\n";
  if (!meta) throw std::runtime_error("cannot write " + (options.out / "meta.json").string());
  std::fprintf(stderr, "wrote %s and %s in %.1f s\n", (options.out / "meta.json").c_str(),
               (options.out / "runs.jsonl").c_str(),
               std::chrono::duration<double>(Clock::now() - started).count());
  return 0;
}

}  // namespace
}  // namespace graspga

int main(int argc, char** argv) {
  try {
    return graspga::run(argc, argv);
  } catch (const graspga::UsageError& error) {
    std::cerr << "graspga-reproduce: " << error.what() << "\n(see graspga-reproduce --help)\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "graspga-reproduce: " << error.what() << "\n";
    return 1;
  }
}
