// graspga-agreement: compares the fast evaluator with the Qhull reference on the built-in
// objects. For each object, cone edge count and metric: N random grasps plus K force-closure
// grasps (found with the fast test, so that epsilon itself is compared often enough), printing
// the verdict mismatches, the epsilon mismatches (beyond 1e-9 relative), the largest relative
// error, the fallbacks to the reference, and the time per grasp of both. With --ga G, also G
// distinct grasps that GA runs (the paper's parameters, seeds S, S+1, ...) evaluated: the grasps a
// search actually asks about, concentrated near force closure. --long is the 10^6-grasp check
// (docs/performance.md): L1, m = 4 and 8, the three objects, random, force-closure and GA grasps.
// Exit status: 0 if everything agrees, 1 on any mismatch, 2 on a usage error.

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/quality/fast_grasp_evaluator.h"
#include "core/search/genetic_algorithm.h"
#include "core/search/random_search.h"
#include "io/object_source.h"

namespace {

using graspga::ContactModel;
using graspga::FastGraspEvaluator;
using graspga::Grasp;
using graspga::GraspProblem;
using graspga::QhullGraspEvaluator;
using graspga::QualityMetric;
using graspga::Random;

// Verdicts may differ only where the true epsilon is at the force-closure tolerance (1e-12).
constexpr double kBoundaryBand = 1e-10;
constexpr double kRelative = 1e-9;
constexpr double kAbsolute = 1e-15;

struct Options {
  int grasps = 10000;
  int closure = 200;
  int ga = 0;
  bool long_run = false;
  std::vector<std::string> objects = {"duck", "torus", "ellipsoid42"};
  std::vector<int> edges = {4, 8};
  std::vector<QualityMetric> metrics = {QualityMetric::kL1};
  long points = 1200;
  std::uint64_t seed = 1;
};

const char* const kUsage =
    "usage: graspga-agreement [--grasps N] [--closure K] [--ga G] [--long]\n"
    "                         [--objects duck,torus,ellipsoid42] [--edges 4,8]\n"
    "                         [--metric l1|linf|both] [--points 1200] [--seed S]\n"
    "  N random grasps, K force-closure grasps and G distinct grasps evaluated by GA runs per\n"
    "  object and edge count (default 10000, 200, 0). The L-infinity reference hull has\n"
    "  (m+1)^4 points: m <= 4 only (137 ms a grasp).\n"
    "  --long: 1,002,000 grasps, L1: per object 180000 + 20000 + 50000 at m = 4 and\n"
    "  60000 + 6000 + 18000 at m = 8 (the Qhull reference takes ~0.5 and ~4 ms a grasp there;\n"
    "  about 25 minutes of one core). --grasps/--closure/--ga/--edges/--metric do not apply.\n";

/// Random, force-closure and GA grasps of one row.
struct Counts {
  int grasps = 0;
  int closure = 0;
  int ga = 0;
};

Counts counts_for(const Options& options, int edges) {
  if (!options.long_run) return {options.grasps, options.closure, options.ga};
  return edges <= 4 ? Counts{180000, 20000, 50000} : Counts{60000, 6000, 18000};
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

long parse_count(const std::string& flag, const std::string& text, long minimum) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < minimum) {
    throw std::invalid_argument(flag + " " + text +
                                " is not an integer >= " + std::to_string(minimum));
  }
  return value;
}

Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (flag == "--long") {
      options.long_run = true;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "--grasps") {
      options.grasps = static_cast<int>(parse_count(flag, value, 0));
    } else if (flag == "--closure") {
      options.closure = static_cast<int>(parse_count(flag, value, 0));
    } else if (flag == "--ga") {
      options.ga = static_cast<int>(parse_count(flag, value, 0));
    } else if (flag == "--objects") {
      options.objects = split(value);
    } else if (flag == "--edges") {
      options.edges.clear();
      for (const auto& e : split(value)) {
        options.edges.push_back(static_cast<int>(parse_count(flag, e, 3)));
      }
    } else if (flag == "--metric") {
      if (value == "both") {
        options.metrics = {QualityMetric::kL1, QualityMetric::kLinf};
      } else {
        options.metrics = {graspga::parse_quality_metric(value)};
      }
    } else if (flag == "--points") {
      options.points = parse_count(flag, value, 4);
    } else if (flag == "--seed") {
      options.seed = static_cast<std::uint64_t>(parse_count(flag, value, 0));
    } else {
      throw std::invalid_argument("unknown option '" + flag + "'");
    }
  }
  if (options.long_run) {
    options.edges = {4, 8};
    options.metrics = {QualityMetric::kL1};
  }
  for (const QualityMetric metric : options.metrics) {
    for (const int e : options.edges) {
      if (metric == QualityMetric::kLinf && e > 4) {
        throw std::invalid_argument("--metric linf with " + std::to_string(e) +
                                    " edges: the reference hull of " +
                                    std::to_string((e + 1) * (e + 1) * (e + 1) * (e + 1)) +
                                    " points is out of reach (use --edges 3 or 4)");
      }
    }
  }
  return options;
}

struct Row {
  int grasps = 0;
  int reference_closure = 0;
  int fast_closure = 0;
  int band_mismatches = 0;     // verdicts differing with both epsilons below kBoundaryBand
  int verdict_mismatches = 0;  // any other verdict difference (epsilon() or force_closure())
  int epsilon_mismatches = 0;  // both force closure, beyond kRelative
  double max_relative = 0.0;
  double max_absolute = 0.0;
  long long fallbacks = 0;  // evaluations (epsilon() and force_closure()) sent to Qhull
  double fast_us = 0.0;
  double reference_us = 0.0;
};

/// This thread's CPU time (s), so that a shared machine charges neither evaluator.
double cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// Passes every grasp a search asks about to a FastGraspEvaluator and records it. One thread.
class RecordingEvaluator final : public graspga::GraspEvaluator {
 public:
  RecordingEvaluator(FastGraspEvaluator& inner, std::vector<Grasp>& seen)
      : inner_(inner), seen_(seen) {}
  double epsilon(const Grasp& grasp) override {
    seen_.push_back(grasp);
    return inner_.epsilon(grasp);
  }
  std::unique_ptr<graspga::GraspEvaluator> clone() const override {
    throw std::logic_error("RecordingEvaluator is single-threaded");
  }

 private:
  FastGraspEvaluator& inner_;
  std::vector<Grasp>& seen_;
};

/// `count` distinct grasps (as index sets) that GA runs with the paper's parameters evaluated,
/// from runs with seeds first_seed, first_seed + 1, ... in the order they were evaluated.
std::vector<Grasp> ga_grasps(const GraspProblem& problem, int count, std::uint64_t first_seed) {
  std::vector<Grasp> grasps;
  std::set<Grasp> known;
  FastGraspEvaluator fast(problem);
  for (std::uint64_t seed = first_seed; static_cast<int>(grasps.size()) < count; ++seed) {
    std::vector<Grasp> seen;
    RecordingEvaluator recorder(fast, seen);
    graspga::SearchParameters parameters;  // the paper's: population 100, 100 generations
    parameters.seed = seed;
    Random rng(seed);
    graspga::run_genetic_algorithm(recorder, problem.size(), parameters, rng);
    for (const Grasp& g : seen) {
      if (static_cast<int>(grasps.size()) == count) break;
      if (known.insert(graspga::ForceClosureArchive::canonical(g)).second) grasps.push_back(g);
    }
  }
  return grasps;
}

Row compare(const GraspProblem& problem, const std::vector<Grasp>& grasps) {
  QhullGraspEvaluator reference(problem);
  FastGraspEvaluator fast(problem);
  Row row;
  // Each evaluator over all grasps in one timed block (the clock is too slow to read per grasp).
  std::vector<double> fast_epsilons, reference_epsilons;
  fast_epsilons.reserve(grasps.size());
  reference_epsilons.reserve(grasps.size());
  const double t0 = cpu_seconds();
  for (const Grasp& g : grasps) fast_epsilons.push_back(fast.epsilon(g));
  const double t1 = cpu_seconds();
  for (const Grasp& g : grasps) reference_epsilons.push_back(reference.epsilon(g));
  const double t2 = cpu_seconds();
  const double fast_seconds = t1 - t0;
  const double reference_seconds = t2 - t1;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const Grasp& g = grasps[i];
    const double eps = fast_epsilons[i];
    const double ref = reference_epsilons[i];
    const bool closure = fast.force_closure(g);
    ++row.grasps;
    row.reference_closure += ref > 0.0;
    row.fast_closure += eps > 0.0;
    if ((ref > 0.0) != (eps > 0.0) || (eps > 0.0) != closure) {
      if (std::max(ref, eps) < kBoundaryBand) {
        ++row.band_mismatches;
      } else {
        ++row.verdict_mismatches;
        std::fprintf(stderr,
                     "  verdict mismatch {%d %d %d %d}: reference %.17g fast %.17g "
                     "force_closure %d\n",
                     g[0], g[1], g[2], g[3], ref, eps, closure);
      }
      continue;
    }
    if (ref > 0.0) {
      const double error = std::abs(eps - ref);
      row.max_absolute = std::max(row.max_absolute, error);
      row.max_relative = std::max(row.max_relative, error / ref);
      if (error > kRelative * ref + kAbsolute) {
        ++row.epsilon_mismatches;
        std::fprintf(stderr, "  epsilon mismatch {%d %d %d %d}: reference %.17g fast %.17g\n", g[0],
                     g[1], g[2], g[3], ref, eps);
      }
    }
  }
  row.fast_us = 1e6 * fast_seconds / std::max(1, row.grasps);
  row.reference_us = 1e6 * reference_seconds / std::max(1, row.grasps);
  row.fallbacks = fast.counters().fallbacks;
  return row;
}

int run(const Options& options) {
  std::printf("%-12s %2s %-4s %7s %6s %6s %6s %9s %8s %9s %10s %10s %9s %10s %10s\n", "object", "m",
              "eps", "grasps", "ga", "ref_fc", "fast_fc", "band_mis", "verd_mis", "eps_mis",
              "max_rel", "max_abs", "fallback", "fast_us", "qhull_us");
  bool agree = true;
  Row total;
  for (const std::string& name : options.objects) {
    Random sampling(graspga::derive_seed(options.seed, graspga::kSamplingStream));
    const graspga::LoadedObject object = graspga::load_object(name, options.points, sampling);
    for (const QualityMetric metric : options.metrics) {
      for (const int edges : options.edges) {
        ContactModel model;
        model.cone_edges = edges;
        model.metric = metric;
        const GraspProblem problem(object.points, model);
        const Counts counts = counts_for(options, edges);
        Random rng(options.seed + static_cast<std::uint64_t>(edges));
        std::vector<Grasp> grasps;
        for (int i = 0; i < counts.grasps; ++i) {
          grasps.push_back(
              graspga::random_distinct_grasp(graspga::kDefaultFingers, problem.size(), rng));
        }
        FastGraspEvaluator finder(problem);
        for (int found = 0; found < counts.closure;) {
          const Grasp g =
              graspga::random_distinct_grasp(graspga::kDefaultFingers, problem.size(), rng);
          if (finder.force_closure(g)) {
            grasps.push_back(g);
            ++found;
          }
        }
        const std::vector<Grasp> from_ga = ga_grasps(problem, counts.ga, options.seed);
        grasps.insert(grasps.end(), from_ga.begin(), from_ga.end());
        const Row row = compare(problem, grasps);
        agree = agree && row.verdict_mismatches == 0 && row.epsilon_mismatches == 0;
        total.grasps += row.grasps;
        total.reference_closure += row.reference_closure;
        total.fast_closure += row.fast_closure;
        total.band_mismatches += row.band_mismatches;
        total.verdict_mismatches += row.verdict_mismatches;
        total.epsilon_mismatches += row.epsilon_mismatches;
        total.max_relative = std::max(total.max_relative, row.max_relative);
        total.max_absolute = std::max(total.max_absolute, row.max_absolute);
        total.fallbacks += row.fallbacks;
        std::printf(
            "%-12s %2d %-4s %7d %6zu %6d %6d %9d %8d %9d %10.2e %10.2e %9lld %10.2f %10.1f\n",
            name.c_str(), edges, graspga::to_string(metric).c_str(), row.grasps, from_ga.size(),
            row.reference_closure, row.fast_closure, row.band_mismatches, row.verdict_mismatches,
            row.epsilon_mismatches, row.max_relative, row.max_absolute, row.fallbacks, row.fast_us,
            row.reference_us);
        std::fflush(stdout);
      }
    }
  }
  std::printf(
      "total: %d grasps, %d force closure (reference), %d band / %d verdict / %d epsilon "
      "mismatches, max relative error %.2e, max absolute %.2e, %lld fallbacks\n",
      total.grasps, total.reference_closure, total.band_mismatches, total.verdict_mismatches,
      total.epsilon_mismatches, total.max_relative, total.max_absolute, total.fallbacks);
  std::printf("%s\n", agree ? "agreement: all verdicts and epsilons match"
                            : "agreement: MISMATCHES (see stderr)");
  return agree ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse_options(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspga-agreement: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspga-agreement: %s\n", e.what());
    return 2;
  }
}
