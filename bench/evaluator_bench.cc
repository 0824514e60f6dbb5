// graspga-evaluator-bench: cost of one grasp evaluation by the Qhull reference and by the fast
// evaluator (its force-closure test alone, and epsilon), on random grasps of the built-in objects
// (1200 points) with 4 and 8 cone edges, and on force-closure grasps (where epsilon costs most);
// 4-finger grasps, and on the duck 3- and 5-finger grasps too (benchmarks tagged /d3, /d5).
// Every fast benchmark reports its speed-up over the reference measured in the same run, in
// thread CPU time ("speedup"), and the grasps it sent to the reference ("fallbacks"). On
// force-closure grasps (L1) the reference is timed on the same grasps right before and after the
// fast loop ("reference_us"). The quality measures beyond epsilon are timed too (volume/,
// robust_sample/).

#include <benchmark/benchmark.h>
#include <time.h>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "core/quality/fast_grasp_evaluator.h"
#include "core/quality/grasp_measures.h"
#include "core/search/random_search.h"
#include "io/object_source.h"

namespace graspga {
namespace {

constexpr Eigen::Index kPoints = 1200;
constexpr int kRandomGrasps = 4096;
constexpr int kClosureGrasps = 512;

enum class GraspSet { kRandom, kForceClosure };

/// One object and contact model with its grasps, built once per process.
struct Workload {
  std::unique_ptr<GraspProblem> problem;
  std::vector<Grasp> random;
  std::vector<Grasp> closure;  // force-closure grasps (by the fast test, checked by Qhull)

  const std::vector<Grasp>& grasps(GraspSet set) const {
    return set == GraspSet::kRandom ? random : closure;
  }
};

const Workload& workload(const std::string& object, int edges, QualityMetric metric, int fingers) {
  static std::map<std::tuple<std::string, int, QualityMetric, int>, Workload> cache;
  const auto key = std::make_tuple(object, edges, metric, fingers);
  auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  Workload& w = cache[key];
  Random sampling(derive_seed(1, kSamplingStream));
  ContactModel model;
  model.cone_edges = edges;
  model.metric = metric;
  w.problem = std::make_unique<GraspProblem>(load_object(object, kPoints, sampling).points, model);
  Random rng(2);
  for (int i = 0; i < kRandomGrasps; ++i)
    w.random.push_back(random_distinct_grasp(fingers, kPoints, rng));
  FastGraspEvaluator fast(*w.problem);
  // Fewer at m = 8, where the reference takes 3 ms a grasp and times them twice per fast run.
  const int closure_grasps = edges > 4 ? kClosureGrasps / 4 : kClosureGrasps;
  while (static_cast<int>(w.closure.size()) < closure_grasps) {
    const Grasp g = random_distinct_grasp(fingers, kPoints, rng);
    if (fast.force_closure(g)) w.closure.push_back(g);
  }
  return w;
}

/// Reference cost per grasp (ns) of each workload and grasp set, as last measured in this run.
using ReferenceKey = std::tuple<std::string, int, QualityMetric, GraspSet, int>;
std::map<ReferenceKey, double>& reference_ns() {
  static std::map<ReferenceKey, double> times;
  return times;
}

/// This thread's CPU time (ns): the machine may be shared, and wall time would charge the
/// reference and the fast evaluator for other processes unequally.
double cpu_ns() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e9 * static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec);
}

/// The reference's cost on this set, measured now (outside any timed loop) if no Qhull
/// benchmark of it has run yet; 0 where the reference is out of reach (L-infinity beyond m = 4:
/// a hull of 6561 points).
double reference_cost(const std::string& object, int edges, QualityMetric metric, GraspSet set,
                      int fingers) {
  if (metric == QualityMetric::kLinf && edges > 4) return 0.0;
  auto& times = reference_ns();
  const auto key = std::make_tuple(object, edges, metric, set, fingers);
  if (times.count(key) == 0) {
    const Workload& w = workload(object, edges, metric, fingers);
    QhullGraspEvaluator reference(*w.problem);
    const int count = metric == QualityMetric::kL1 ? 200 : 3;
    const double start = cpu_ns();
    for (int i = 0; i < count; ++i) {
      benchmark::DoNotOptimize(reference.epsilon(w.grasps(set)[static_cast<std::size_t>(i)]));
    }
    times[key] = (cpu_ns() - start) / count;
  }
  return times[key];
}

void qhull_epsilon(benchmark::State& state, const std::string& object, int edges,
                   QualityMetric metric, GraspSet set, int fingers) {
  const Workload& w = workload(object, edges, metric, fingers);
  const auto& grasps = w.grasps(set);
  QhullGraspEvaluator reference(*w.problem);
  std::size_t next = 0;
  const double start = cpu_ns();
  for (auto _ : state) {
    benchmark::DoNotOptimize(reference.epsilon(grasps[next]));
    next = (next + 1) % grasps.size();
  }
  reference_ns()[std::make_tuple(object, edges, metric, set, fingers)] =
      (cpu_ns() - start) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
}

/// The reference's cost per grasp (ns) on `grasps`, measured now.
double reference_now(const GraspProblem& problem, const std::vector<Grasp>& grasps) {
  QhullGraspEvaluator reference(problem);
  const double start = cpu_ns();
  for (const Grasp& g : grasps) benchmark::DoNotOptimize(reference.epsilon(g));
  return (cpu_ns() - start) / static_cast<double>(grasps.size());
}

/// Force-closure grasps of the L1 speed-up target: the reference is timed on the same grasps
/// right before and right after the fast loop, so both fall in the same phase of a machine whose
/// speed drifts by ~15 % over seconds.
bool adjacent_reference(QualityMetric metric, GraspSet set) {
  return metric == QualityMetric::kL1 && set == GraspSet::kForceClosure;
}

void fast_evaluation(benchmark::State& state, const std::string& object, int edges,
                     QualityMetric metric, GraspSet set, bool test_only, int fingers) {
  const Workload& w = workload(object, edges, metric, fingers);
  const bool adjacent = adjacent_reference(metric, set);
  const auto& grasps = w.grasps(set);
  const double before = adjacent ? reference_now(*w.problem, grasps) : 0.0;
  FastGraspEvaluator fast(*w.problem);
  std::size_t next = 0;
  const double start = cpu_ns();
  if (test_only) {
    for (auto _ : state) {
      benchmark::DoNotOptimize(fast.force_closure(grasps[next]));
      next = (next + 1) % grasps.size();
    }
  } else {
    for (auto _ : state) {
      benchmark::DoNotOptimize(fast.epsilon(grasps[next]));
      next = (next + 1) % grasps.size();
    }
  }
  const double ns = (cpu_ns() - start) / static_cast<double>(state.iterations());
  const double reference = adjacent ? 0.5 * (before + reference_now(*w.problem, grasps))
                                    : reference_cost(object, edges, metric, set, fingers);
  const FastEvaluatorCounters& c = fast.counters();
  state.SetItemsProcessed(state.iterations());
  if (reference > 0.0) state.counters["speedup"] = reference / ns;
  if (adjacent) state.counters["reference_us"] = reference / 1000.0;
  state.counters["fallbacks"] = static_cast<double>(c.fallbacks);
  state.counters["closure_pct"] =
      100.0 * static_cast<double>(c.force_closure) / static_cast<double>(c.evaluations);
  if (!test_only && c.polytope_runs > 0) {
    state.counters["expansions"] =
        static_cast<double>(c.polytope_expansions) / static_cast<double>(c.polytope_runs);
  }
}

/// The quality measures beyond epsilon (core/quality/grasp_measures.h) on force-closure grasps: the
/// wrench-space volume (one triangulated Qhull hull a grasp), and one robust-epsilon sample
/// (every contact moved within `radius` of it, then an epsilon), per iteration.
void wrench_volume(benchmark::State& state, const std::string& object, int edges,
                   QualityMetric metric) {
  const Workload& w = workload(object, edges, metric, 4);
  QhullQuality hull;
  std::size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wrench_space_volume(*w.problem, w.closure[next], hull));
    next = (next + 1) % w.closure.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void robust_sample(benchmark::State& state, const std::string& object, int edges, double radius) {
  const Workload& w = workload(object, edges, QualityMetric::kL1, 4);
  RobustEpsilon robust(*w.problem, radius, EvaluatorKind::kFast);
  for (const Grasp& g : w.closure)
    for (const auto index : g) robust.nearby(index);  // the grid query once a contact, untimed
  Random rng(3);
  std::size_t next = 0;
  double neighbours = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(robust.evaluate(w.closure[next], 1, rng));
    next = (next + 1) % w.closure.size();
  }
  for (const Grasp& g : w.closure)
    for (const auto index : g) neighbours += static_cast<double>(robust.nearby(index).size());
  state.counters["points_within_r"] = neighbours / (4.0 * static_cast<double>(w.closure.size()));
  state.SetItemsProcessed(state.iterations());
}

void register_all() {
  for (const std::string object : {"duck", "torus", "ellipsoid42"}) {
    for (const int edges : {4, 8}) {
      const std::string tag = object + "/m" + std::to_string(edges);
      const auto l1 = QualityMetric::kL1;
      // Qhull first, so the fast benchmarks after it compare with this run's reference.
      benchmark::RegisterBenchmark(("qhull_epsilon/random/" + tag).c_str(), qhull_epsilon, object,
                                   edges, l1, GraspSet::kRandom, 4)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("qhull_epsilon/closure/" + tag).c_str(), qhull_epsilon, object,
                                   edges, l1, GraspSet::kForceClosure, 4)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("fast_force_closure/random/" + tag).c_str(), fast_evaluation,
                                   object, edges, l1, GraspSet::kRandom, true, 4)
          ->Unit(benchmark::kNanosecond);
      benchmark::RegisterBenchmark(("fast_epsilon/random/" + tag).c_str(), fast_evaluation, object,
                                   edges, l1, GraspSet::kRandom, false, 4)
          ->Unit(benchmark::kNanosecond);
      benchmark::RegisterBenchmark(("fast_epsilon/closure/" + tag).c_str(), fast_evaluation, object,
                                   edges, l1, GraspSet::kForceClosure, false, 4)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  // L-infinity: the reference hull has (m+1)^4 points (625 for m = 4, 137 ms a grasp), the fast
  // evaluator never forms them (Minkowski support function).
  const auto linf = QualityMetric::kLinf;
  benchmark::RegisterBenchmark("qhull_epsilon/closure/duck/m4/linf", qhull_epsilon, "duck", 4, linf,
                               GraspSet::kForceClosure, 4)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(8);
  benchmark::RegisterBenchmark("fast_epsilon/closure/duck/m4/linf", fast_evaluation, "duck", 4,
                               linf, GraspSet::kForceClosure, false, 4)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("fast_epsilon/closure/duck/m8/linf", fast_evaluation, "duck", 8,
                               linf, GraspSet::kForceClosure, false, 4)
      ->Unit(benchmark::kMicrosecond);
  // Quality measures: volume (L1 m = 4 and 8, L-infinity m = 4) and one robust sample at
  // r = 2 % and 5 % of the duck's bounding-box diagonal (2.5).
  for (const int edges : {4, 8}) {
    benchmark::RegisterBenchmark(("volume/closure/duck/m" + std::to_string(edges)).c_str(),
                                 wrench_volume, "duck", edges, QualityMetric::kL1)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("volume/closure/duck/m4/linf", wrench_volume, "duck", 4, linf)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(8);
  for (const double radius : {0.05, 0.125}) {
    benchmark::RegisterBenchmark(
        ("robust_sample/closure/duck/m4/r" + std::to_string(radius).substr(0, 5)).c_str(),
        robust_sample, "duck", 4, radius)
        ->Unit(benchmark::kMicrosecond);
  }
  // Hands of 3 and 5 fingers (L1, the duck, m = 4 and 8): tagged /d3 and /d5.
  for (const int fingers : {3, 5}) {
    for (const int edges : {4, 8}) {
      const std::string tag = "duck/m" + std::to_string(edges) + "/d" + std::to_string(fingers);
      const auto l1 = QualityMetric::kL1;
      benchmark::RegisterBenchmark(("qhull_epsilon/random/" + tag).c_str(), qhull_epsilon, "duck",
                                   edges, l1, GraspSet::kRandom, fingers)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("qhull_epsilon/closure/" + tag).c_str(), qhull_epsilon, "duck",
                                   edges, l1, GraspSet::kForceClosure, fingers)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("fast_force_closure/random/" + tag).c_str(), fast_evaluation,
                                   "duck", edges, l1, GraspSet::kRandom, true, fingers)
          ->Unit(benchmark::kNanosecond);
      benchmark::RegisterBenchmark(("fast_epsilon/random/" + tag).c_str(), fast_evaluation, "duck",
                                   edges, l1, GraspSet::kRandom, false, fingers)
          ->Unit(benchmark::kNanosecond);
      benchmark::RegisterBenchmark(("fast_epsilon/closure/" + tag).c_str(), fast_evaluation, "duck",
                                   edges, l1, GraspSet::kForceClosure, false, fingers)
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace
}  // namespace graspga

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  graspga::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
