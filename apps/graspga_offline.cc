// graspga-offline: plans grasps on one object without any service, printing progress and the
// best grasps, optionally writing the graspga.run/1 record and the sampled points.

#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/offline_options.h"
#include "cli/grasp_table.h"
#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/planner.h"
#include "hand/fitting/grasp_hand_fit.h"
#include "io/hand_file.h"
#include "io/object_source.h"
#include "io/point_file.h"
#include "io/run_json.h"

namespace {

using graspga::GenerationReport;

void print_progress(const GenerationReport& g, int generations) {
  std::fprintf(stderr, "gen %4d/%d  evals %7lld  best eps %.6e  mean %.3e  unique %6zu  %s\n",
               g.generation, generations, static_cast<long long>(g.evaluations), g.best_epsilon,
               g.mean_fitness, g.unique_force_closure, graspga::format_grasp(g.best_grasp).c_str());
}

int run(const graspga::OfflineOptions& options) {
  using Clock = std::chrono::steady_clock;
  graspga::Random sampling_rng(
      graspga::derive_seed(options.parameters.search.seed, graspga::kSamplingStream));
  graspga::LoadedObject object =
      graspga::load_object(options.object, options.parameters.points, sampling_rng);
  std::fprintf(stderr, "object %s (%s): %lld points, normals from %s\n", object.name.c_str(),
               object.source.c_str(), static_cast<long long>(object.points.size()),
               object.normals_origin.c_str());
  for (const std::string& warning : object.warnings)
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  const graspga::PlanParameters& parameters = options.parameters;
  const double scale =
      graspga::size_factor(object.points.positions, parameters.scale, parameters.fit_size);
  if (scale != 1.0) {
    object.points.positions *= scale;
    std::fprintf(stderr, "object scaled by %.6g\n", scale);
  }
  // The hand is loaded before the search, so that a wrong name or file fails at once.
  std::shared_ptr<const graspga::hand::HandModel> hand;
  if (parameters.hand_name != "none") hand = graspga::load_hand(parameters.hand_name);
  if (!options.points_out_path.empty()) {
    graspga::write_ply(options.points_out_path, object.points);
    std::fprintf(stderr, "wrote %s\n", options.points_out_path.c_str());
  }

  // The problem owns the points from here: a 10^6-point object is not held twice.
  const graspga::GraspProblem problem(std::move(object.points), parameters.contact_model);
  graspga::Random search_rng(parameters.search.seed);
  const int generations = parameters.search.generations;
  const auto start = Clock::now();
  const graspga::HandFit fit_hand =
      hand ? graspga::hand::grasp_hand_fit(*hand, problem.points(), parameters)
           : graspga::HandFit{};
  const graspga::SearchResult result =
      graspga::plan_search(problem, parameters.search, parameters.hand, parameters.evaluator,
                           search_rng, [&](const GenerationReport& g) {
                             if (!options.quiet) print_progress(g, generations);
                             return true;
                           });
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

  // The summary goes where it does not mix with a JSON record on standard output.
  FILE* summary = options.json_path == "-" ? stderr : stdout;
  std::fprintf(summary,
               "%s on %s: %lld evaluations in %.3f s, %zu unique force-closure grasps "
               "(%zu in the final population)\n",
               graspga::to_string(parameters.search.method).c_str(), object.name.c_str(),
               static_cast<long long>(result.evaluations), elapsed, result.archive.size(),
               result.final_population_force_closure);
  graspga::RunRecord record =
      graspga::make_run_record(object.name, object.source, problem, parameters, result, elapsed, {},
                               fit_hand, hand ? hand->name() : "");
  record.object_scale = scale;
  graspga::print_hand_fits(summary, record);
  graspga::print_grasp_table(summary, record.grasps);

  if (!options.json_path.empty()) {
    graspga::write_run_json(record, options.json_path);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  graspga::OfflineOptions options;
  try {
    options = graspga::parse_offline_options(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const graspga::UsageError& error) {
    std::cerr << "graspga-offline: " << error.what() << "\n";
    return 2;
  }
  if (options.help) {
    std::cout << graspga::offline_usage();
    return 0;
  }
  try {
    return run(options);
  } catch (const std::exception& error) {
    std::cerr << "graspga-offline: " << error.what() << "\n";
    return 1;
  }
}
