// graspga-optimum: evaluates every D-finger grasp of one object and reports the certified
// optimum, the exact number of force-closure grasps and the quantiles of their epsilon.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/optimum_certify.h"
#include "apps/optimum_options.h"
#include "apps/optimum_record.h"
#include "cli/grasp_table.h"
#include "core/search/exhaustive_search.h"
#include "core/search/search_progress.h"
#include "io/object_source.h"

namespace {

using Clock = std::chrono::steady_clock;

/// The quantiles reported: the median, the tails, and the extremes.
const std::vector<double> kQuantiles = {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999, 1.0};

std::string format_seconds(double s) {
  char text[32];
  if (s < 60) {
    std::snprintf(text, sizeof text, "%.0fs", s);
  } else {
    std::snprintf(text, sizeof text, "%dm%02ds", static_cast<int>(s) / 60,
                  static_cast<int>(s) % 60);
  }
  return text;
}

/// A bar redrawn in place on a terminal; on a pipe, a line at every 10%.
class ProgressBar {
 public:
  explicit ProgressBar(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(std::int64_t done, std::int64_t total) {
    if (quiet_ || total == 0) return;
    const double fraction = static_cast<double>(done) / static_cast<double>(total);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    if (!tty_) {
      const int decile = static_cast<int>(fraction * 10);
      if (decile <= last_decile_) return;
      last_decile_ = decile;
      std::fprintf(stderr, "%3d%%  %lld of %lld grasps  %s elapsed\n", decile * 10,
                   static_cast<long long>(done), static_cast<long long>(total),
                   format_seconds(elapsed).c_str());
      return;
    }
    const int width = 30, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r[%s%s] %5.1f%%  %.3g of %.3g grasps  %s left ",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(), 100 * fraction,
                 static_cast<double>(done), static_cast<double>(total),
                 format_seconds(eta).c_str());
    if (done == total) std::fprintf(stderr, "\n");
  }

 private:
  bool quiet_, tty_;
  int last_decile_ = -1;
  Clock::time_point start_ = Clock::now();
};

int run(const graspga::OptimumOptions& options) {
  const graspga::PlanParameters& p = options.parameters;
  graspga::Random sampling_rng(graspga::derive_seed(p.search.seed, graspga::kSamplingStream));
  const graspga::LoadedObject object = graspga::load_object(options.object, p.points, sampling_rng);
  for (const std::string& warning : object.warnings)
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  const graspga::GraspProblem problem(object.points, p.contact_model);
  if (options.certify) return graspga::run_certify(options, object, problem);
  graspga::ExhaustiveParameters parameters;
  parameters.fingers = p.search.fingers;
  parameters.threads = graspga::resolve_threads(p.search.threads);
  parameters.top_k = options.top_k;
  parameters.distribution = options.distribution;
  parameters.evaluator = p.evaluator;
  const std::int64_t total = graspga::binomial(problem.size(), parameters.fingers);
  std::fprintf(stderr,
               "object %s (%s): %lld points; %d fingers, %d-edge pyramids at %g deg, %s; "
               "%lld grasps on %d threads\n",
               object.name.c_str(), object.source.c_str(), static_cast<long long>(problem.size()),
               parameters.fingers, p.contact_model.cone_edges,
               p.contact_model.friction_half_angle_deg,
               graspga::to_string(p.contact_model.metric).c_str(), static_cast<long long>(total),
               parameters.threads);

  ProgressBar bar(options.quiet);
  const auto start = Clock::now();
  const graspga::ExhaustiveResult result = graspga::exhaustive_search(
      problem, parameters, [&](std::int64_t done, std::int64_t all) { bar(done, all); });
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

  FILE* summary = options.json_path == "-" ? stderr : stdout;
  std::fprintf(
      summary,
      "%lld grasps, %lld force closure (%.4f%%), %lld epsilons evaluated, %lld pruned, "
      "in %.1f s\n",
      static_cast<long long>(result.grasps), static_cast<long long>(result.force_closure),
      100.0 * static_cast<double>(result.force_closure) / static_cast<double>(result.grasps),
      static_cast<long long>(result.evaluated), static_cast<long long>(result.pruned), elapsed);
  if (result.best.empty()) {
    std::fprintf(summary, "no force-closure grasp: the optimum is 0\n");
  } else {
    std::fprintf(summary, "optimum epsilon %.9e  %s\n", result.best[0].epsilon,
                 graspga::format_grasp(result.best[0].indices).c_str());
  }
  nlohmann::ordered_json quantiles = nlohmann::ordered_json::object();
  if (!result.epsilons.empty()) {
    std::fprintf(summary, "epsilon quantiles of the force-closure grasps:");
    for (const double q : kQuantiles) {
      const double value = graspga::quantile(result.epsilons, q);
      char key[16];
      std::snprintf(key, sizeof key, "%g", q);
      quantiles[key] = value;
      std::fprintf(summary, "  p%g %.4e", 100 * q, value);
    }
    std::fprintf(summary, "\n");
  }
  const std::size_t shown = std::min<std::size_t>(result.best.size(), 10);
  if (shown > 0) std::fprintf(summary, "rank  epsilon          contacts\n");
  for (std::size_t i = 0; i < shown; ++i) {
    std::fprintf(summary, "%4zu  %.9e  %s\n", i + 1, result.best[i].epsilon,
                 graspga::format_grasp(result.best[i].indices).c_str());
  }

  if (!options.json_path.empty()) {
    nlohmann::ordered_json record =
        graspga::optimum_record("graspga.optimum/1", object, problem, p);
    record["fingers"] = parameters.fingers;
    record["evaluator"] = graspga::to_string(parameters.evaluator);
    record["grasps"] = result.grasps;
    record["force_closure"] = result.force_closure;
    record["evaluated"] = result.evaluated;
    record["pruned"] = result.pruned;
    record["threads"] = parameters.threads;
    record["elapsed_s"] = elapsed;
    record["optimum"] = result.best.empty() ? 0.0 : result.best[0].epsilon;
    record["quantiles"] = quantiles;
    nlohmann::ordered_json best = nlohmann::ordered_json::array();
    for (const auto& grasp : result.best) {
      best.push_back({{"indices", std::vector<int>(grasp.indices.begin(), grasp.indices.end())},
                      {"epsilon", grasp.epsilon}});
    }
    record["best"] = best;
    graspga::write_optimum_record(record, options.json_path);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  graspga::OptimumOptions options;
  try {
    options = graspga::parse_optimum_options(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const graspga::UsageError& error) {
    std::cerr << "graspga-optimum: " << error.what() << "\n";
    return 2;
  }
  if (options.help) {
    std::cout << graspga::optimum_usage();
    return 0;
  }
  try {
    return run(options);
  } catch (const std::exception& error) {
    std::cerr << "graspga-optimum: " << error.what() << "\n";
    return 1;
  }
}
