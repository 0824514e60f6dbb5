#include "apps/optimum_certify.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/optimum_record.h"
#include "cli/grasp_table.h"
#include "core/common/threads.h"
#include "core/search/certify_search.h"
#include "core/search/exhaustive_search.h"
#include "core/search/planner.h"

namespace graspga {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The climb the pass starts from: the paper's budget (100 x 101 evaluations), the run's seed.
double climb_threshold(const GraspProblem& problem, const PlanParameters& p) {
  SearchParameters search = p.search;
  search.method = SearchMethod::kClimb;
  search.population = 100;
  search.generations = 100;
  Random rng(search.seed);
  const SearchResult result = plan_search(problem, search, p.hand, EvaluatorKind::kFast, rng);
  const auto best = result.archive.best(1);
  return best.empty() ? 0.0 : best[0].epsilon;
}

}  // namespace

int run_certify(const OptimumOptions& options, const LoadedObject& object,
                const GraspProblem& problem) {
  const PlanParameters& p = options.parameters;
  CertifyParameters parameters;
  parameters.fingers = p.search.fingers;
  parameters.threads = resolve_threads(p.search.threads);
  parameters.seed = p.search.seed;
  parameters.constraints = p.hand;
  parameters.evaluator = p.evaluator;
  const auto start = Clock::now();
  parameters.start_threshold = climb_threshold(problem, p);
  const double climb_s = seconds_since(start);
  std::fprintf(stderr,
               "object %s (%s): %lld points; %d fingers, %d-edge pyramids at %g deg, %s; climb "
               "found epsilon %.6e in %.2f s; certifying on %d threads\n",
               object.name.c_str(), object.source.c_str(), static_cast<long long>(problem.size()),
               parameters.fingers, p.contact_model.cone_edges,
               p.contact_model.friction_half_angle_deg, to_string(p.contact_model.metric).c_str(),
               parameters.start_threshold, climb_s, parameters.threads);
  const bool tty = isatty(STDERR_FILENO) != 0;
  double last_line = -1.0;
  const CertifyReport result = certify_search(problem, parameters, [&](const CertifyReport& r) {
    const double elapsed = seconds_since(start);
    const bool stop = options.time_limit_s > 0.0 && elapsed >= options.time_limit_s;
    if (!options.quiet && (tty || elapsed - last_line >= 10.0 || r.certified)) {
      last_line = elapsed;
      std::fprintf(stderr, "%s%7.1f s  best %.6e  bound %.6e  closed %6.2f%%  candidates %lld%s",
                   tty ? "\r" : "", elapsed, r.best.epsilon, r.upper_bound, 100.0 * r.closed_share,
                   static_cast<long long>(r.candidates), tty ? " " : "\n");
    }
    return !stop;
  });
  if (tty && !options.quiet) std::fprintf(stderr, "\n");
  const double elapsed = seconds_since(start);
  FILE* summary = options.json_path == "-" ? stderr : stdout;
  std::fprintf(summary,
               "%lld grasps, %lld examined (%.4f%%), %lld force closure, closed %.2f%%, in %.1f s "
               "(climb %.2f s)\n",
               static_cast<long long>(result.grasps), static_cast<long long>(result.candidates),
               100.0 * static_cast<double>(result.candidates) /
                   static_cast<double>(std::max<std::int64_t>(1, result.grasps)),
               static_cast<long long>(result.evaluated), 100.0 * result.closed_share, elapsed,
               climb_s);
  if (result.certified) {
    std::fprintf(summary, "certified optimum epsilon %.9e  %s\n", result.best.epsilon,
                 result.best.epsilon > 0 ? format_grasp(result.best.indices).c_str()
                                         : "(no force-closure grasp)");
  } else {
    std::fprintf(summary,
                 "stopped at the time limit: best epsilon %.9e  %s; no grasp left is above "
                 "%.9e (gap %.3g %%)\n",
                 result.best.epsilon, format_grasp(result.best.indices).c_str(), result.upper_bound,
                 result.best.epsilon > 0
                     ? 100.0 * (result.upper_bound - result.best.epsilon) / result.best.epsilon
                     : 100.0);
  }
  if (!options.json_path.empty()) {
    nlohmann::ordered_json record = optimum_record("graspga.certify/1", object, problem, p);
    record["fingers"] = parameters.fingers;
    record["threads"] = parameters.threads;
    record["directions"] = parameters.directions;
    record["start_threshold"] = parameters.start_threshold;
    record["climb_s"] = climb_s;
    record["elapsed_s"] = elapsed;
    record["grasps"] = result.grasps;
    record["candidates"] = result.candidates;
    record["evaluated"] = result.evaluated;
    record["closed_share"] = result.closed_share;
    record["certified"] = result.certified;
    record["optimum"] = result.certified ? result.best.epsilon : 0.0;
    record["best"] = {
        {"indices", std::vector<int>(result.best.indices.begin(), result.best.indices.end())},
        {"epsilon", result.best.epsilon}};
    record["upper_bound"] = result.upper_bound;
    write_optimum_record(record, options.json_path);
  }
  return 0;
}

}  // namespace graspga
