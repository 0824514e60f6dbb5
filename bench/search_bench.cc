// graspga-search-bench: wall time of whole searches (docs/performance.md). Prints markdown
// tables; asserts nothing.
//
// (a) The paper's Table I workload: 101,000 evaluations (population 100, generations 1009:
//     population x (generations + 1), the initial population included) of 1200 surface points,
//     for the GA and random search, on duck, torus and ellipsoid42, with threads = 1 and
//     threads = 0 (every core), with the fast evaluator, m = 4 (the paper's pyramid) and m = 8
//     (graspga's default). For the duck also the Qhull reference (seed 1, beside the fast
//     evaluator's run of the same seed and budget): the whole workload at m = 4; at m = 8
//     (about 3.5 ms a grasp) a run of 10,100 evaluations (generations 100) extrapolated to the
//     whole workload by its cost per distinct grasp times the distinct grasps of the same seed's
//     whole fast run (the cache makes a search's cost follow distinct grasps, not evaluations).
// (b) The paper's full GA run (population 100, 100 generations, 1200 points, duck) at m = 8 and
//     m = 4: median of 10 runs (seeds 1..10), threads = 1 and every core.
//
// A run is timed from the GraspProblem's construction to run_search()'s return (what the
// service does for a goal once it has the points): problem, evaluator, thread pool, search.
// Object sampling is not timed. Wall time is what the paper reports; the process CPU time (all
// threads) is printed beside it because the machine may be shared: with one thread, CPU time
// close to wall time means the run had its core to itself.
//
//   graspga-search-bench [--repeats R] [--runs N] [--no-qhull] [--only a|b|qhull]
//     R: runs (seeds 1..R) of each Table I row, default 3; N: runs of (b), default 10;
//     --only qhull: only the Qhull rows of (a) (about 5 minutes of CPU, 4 of wall time).

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/quality/evaluator_factory.h"
#include "core/search/search.h"
#include "io/object_source.h"

namespace {

using graspga::ContactModel;
using graspga::EvaluatorKind;
using graspga::GraspProblem;
using graspga::Random;
using graspga::SearchMethod;
using graspga::SearchParameters;
using graspga::SearchResult;
using Clock = std::chrono::steady_clock;

constexpr Eigen::Index kPoints = 1200;
constexpr std::uint64_t kSamplingSeed = 1;  // object sampling: derive_seed(1, kSamplingStream)

struct Timed {
  double seconds = 0.0;      // wall
  double cpu_seconds = 0.0;  // this process, all threads
  SearchResult result;
};

double process_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

const graspga::PointSet& object_points(const std::string& name) {
  static std::map<std::string, graspga::PointSet> cache;
  auto found = cache.find(name);
  if (found == cache.end()) {
    Random sampling(graspga::derive_seed(kSamplingSeed, graspga::kSamplingStream));
    found = cache.emplace(name, graspga::load_object(name, kPoints, sampling).points).first;
  }
  return found->second;
}

Timed run_once(const std::string& object, int edges, EvaluatorKind kind,
               const SearchParameters& parameters) {
  const graspga::PointSet& points = object_points(object);
  ContactModel model;
  model.cone_edges = edges;
  Random rng(parameters.seed);
  const double cpu_start = process_cpu_seconds();
  const auto start = Clock::now();
  const GraspProblem problem(points, model);
  const auto evaluator = graspga::make_evaluator(problem, kind);
  Timed timed;
  timed.result = graspga::run_search(*evaluator, problem.points(), parameters, rng);
  timed.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  timed.cpu_seconds = process_cpu_seconds() - cpu_start;
  return timed;
}

SearchParameters parameters_for(SearchMethod method, int generations, int threads,
                                std::uint64_t seed) {
  SearchParameters p;
  p.method = method;
  p.population = 100;
  p.generations = generations;
  p.threads = threads;
  p.seed = seed;
  return p;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string loadavg() {
  std::ifstream file("/proc/loadavg");
  std::string one, five, fifteen;
  file >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

const char* threads_label(int threads) { return threads == 0 ? "all" : "1"; }

int all_cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

// The paper's Table I (seconds), for reference: its own hardware, Qhull-era software.
// "-" for explore, which the paper does not have.
std::string paper_seconds(const std::string& object, SearchMethod method) {
  if (method == SearchMethod::kExplore) return "-";
  const bool ga = method == SearchMethod::kGeneticAlgorithm;
  if (object == "ellipsoid42") return ga ? "52" : "58";
  if (object == "torus") return ga ? "112" : "73";
  return ga ? "78" : "47";  // duck
}

void table_one(int repeats, bool fast, bool qhull) {
  constexpr int kGenerations = 1009;  // 100 x (1009 + 1) = 101,000 evaluations
  if (fast) {
    std::printf(
        "\n### (a) Table I workload: 101,000 evaluations, 1200 points (population 100, "
        "generations 1009)\n\n"
        "Median and worst of %d runs (seeds 1..%d) unless stated; 'all' = %d threads; load average "
        "at start %s.\n\n",
        repeats, repeats, all_cores(), loadavg().c_str());
    std::printf(
        "| object | method | m | evaluator | threads | evaluations | distinct (median) | "
        "archive (median) | median s | worst s | median CPU s | paper s |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string object : {"ellipsoid42", "torus", "duck"}) {
      for (const SearchMethod method :
           {SearchMethod::kGeneticAlgorithm, SearchMethod::kRandomSearch, SearchMethod::kExplore}) {
        for (const int edges : {4, 8}) {
          for (const int threads : {1, 0}) {
            std::vector<double> seconds, cpu, distinct, archive;
            std::int64_t evaluations = 0;
            for (int r = 1; r <= repeats; ++r) {
              const Timed t = run_once(
                  object, edges, EvaluatorKind::kFast,
                  parameters_for(method, kGenerations, threads, static_cast<std::uint64_t>(r)));
              seconds.push_back(t.seconds);
              cpu.push_back(t.cpu_seconds);
              distinct.push_back(static_cast<double>(t.result.distinct_evaluations));
              archive.push_back(static_cast<double>(t.result.archive.size()));
              evaluations = t.result.evaluations;
            }
            std::printf(
                "| %s | %s | %d | fast | %s | %lld | %.0f | %.0f | %.3f | %.3f | %.3f | %s |\n",
                object.c_str(), graspga::to_string(method).c_str(), edges, threads_label(threads),
                static_cast<long long>(evaluations), median(distinct), median(archive),
                median(seconds), *std::max_element(seconds.begin(), seconds.end()), median(cpu),
                paper_seconds(object, method).c_str());
            std::fflush(stdout);
          }
        }
      }
    }
  }
  if (!qhull) return;
  std::printf(
      "\nQhull reference on the duck, seed 1, one run each, beside the fast evaluator's run of the "
      "same seed and budget (load average at start %s):\n\n"
      "| object | method | m | threads | evaluations run | qhull distinct | qhull s | qhull CPU s "
      "| "
      "fast distinct | fast s | speed-up | qhull s for 101,000 evaluations |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      loadavg().c_str());
  for (const SearchMethod method : {SearchMethod::kGeneticAlgorithm, SearchMethod::kRandomSearch}) {
    for (const int edges : {4, 8}) {
      for (const int threads : {1, 0}) {
        // m = 4: the whole workload; m = 8: 10,100 evaluations, extrapolated (see the header).
        const int generations = edges == 4 ? kGenerations : 100;
        const auto parameters = parameters_for(method, generations, threads, 1);
        const Timed q = run_once("duck", edges, EvaluatorKind::kQhull, parameters);
        const Timed f = run_once("duck", edges, EvaluatorKind::kFast, parameters);
        char full[64];
        if (generations != kGenerations) {
          const Timed whole = run_once("duck", edges, EvaluatorKind::kFast,
                                       parameters_for(method, kGenerations, threads, 1));
          const double estimate = q.seconds *
                                  static_cast<double>(whole.result.distinct_evaluations) /
                                  static_cast<double>(q.result.distinct_evaluations);
          std::snprintf(full, sizeof full, "~%.0f (x %lld / %lld distinct)", estimate,
                        static_cast<long long>(whole.result.distinct_evaluations),
                        static_cast<long long>(q.result.distinct_evaluations));
        } else {
          std::snprintf(full, sizeof full, "%.1f", q.seconds);
        }
        std::printf(
            "| duck | %s | %d | %s | %lld | %lld | %.2f | %.2f | %lld | %.3f | %.0fx | %s |\n",
            graspga::to_string(method).c_str(), edges, threads_label(threads),
            static_cast<long long>(q.result.evaluations),
            static_cast<long long>(q.result.distinct_evaluations), q.seconds, q.cpu_seconds,
            static_cast<long long>(f.result.distinct_evaluations), f.seconds, q.seconds / f.seconds,
            full);
        std::fflush(stdout);
      }
    }
  }
}

void paper_run(int runs) {
  std::printf(
      "\n### (b) The paper's GA run: population 100, 100 generations (10,100 evaluations), 1200 "
      "points, duck, fast evaluator\n\n"
      "%d runs (seeds 1..%d); 'all' = %d threads; load average at start %s.\n\n"
      "| m | threads | median ms | min ms | max ms | median CPU ms | distinct evaluations median "
      "(min-max) | archive median |\n|---|---|---|---|---|---|---|---|\n",
      runs, runs, all_cores(), loadavg().c_str());
  for (const int edges : {8, 4}) {
    for (const int threads : {1, 0}) {
      run_once("duck", edges, EvaluatorKind::kFast,
               parameters_for(SearchMethod::kGeneticAlgorithm, 100, threads, 1));  // warm-up
      std::vector<double> ms, cpu_ms, distinct, archive;
      for (int r = 1; r <= runs; ++r) {
        const Timed t = run_once("duck", edges, EvaluatorKind::kFast,
                                 parameters_for(SearchMethod::kGeneticAlgorithm, 100, threads,
                                                static_cast<std::uint64_t>(r)));
        ms.push_back(1e3 * t.seconds);
        cpu_ms.push_back(1e3 * t.cpu_seconds);
        distinct.push_back(static_cast<double>(t.result.distinct_evaluations));
        archive.push_back(static_cast<double>(t.result.archive.size()));
      }
      std::printf("| %d | %s | %.2f | %.2f | %.2f | %.2f | %.0f (%.0f-%.0f) | %.0f |\n", edges,
                  threads_label(threads), median(ms), *std::min_element(ms.begin(), ms.end()),
                  *std::max_element(ms.begin(), ms.end()), median(cpu_ms), median(distinct),
                  *std::min_element(distinct.begin(), distinct.end()),
                  *std::max_element(distinct.begin(), distinct.end()), median(archive));
      std::fflush(stdout);
    }
  }
}

const char* const kUsage =
    "usage: graspga-search-bench [--repeats R] [--runs N] [--no-qhull] [--only a|b|qhull]\n"
    "  (a) Table I workload (R runs per row, default 3), (b) paper GA run (N runs, default 10),\n"
    "  qhull: only the Qhull rows of (a).\n";

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  int runs = 10;
  bool qhull = true;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--no-qhull") {
      qhull = false;
    } else if ((flag == "--repeats" || flag == "--runs" || flag == "--only") && i + 1 < argc) {
      const std::string value = argv[++i];
      if (flag == "--only") {
        only = value;
      } else {
        const int n = std::atoi(value.c_str());
        if (n < 1) {
          std::fprintf(stderr, "graspga-search-bench: %s %s is not >= 1\n%s", flag.c_str(),
                       value.c_str(), kUsage);
          return 2;
        }
        (flag == "--repeats" ? repeats : runs) = n;
      }
    } else {
      std::fputs(kUsage, flag == "--help" || flag == "-h" ? stdout : stderr);
      return flag == "--help" || flag == "-h" ? 0 : 2;
    }
  }
  if (!only.empty() && only != "a" && only != "b" && only != "qhull") {
    std::fprintf(stderr, "graspga-search-bench: --only %s (expected a, b or qhull)\n%s",
                 only.c_str(), kUsage);
    return 2;
  }
  std::printf("graspga-search-bench: %d hardware threads\n", all_cores());
  if (only.empty() || only == "b") paper_run(runs);
  if (only != "b") table_one(repeats, only != "qhull", qhull);
  return 0;
}
