#include "core/search_progress.h"

#include <numeric>
#include <stdexcept>
#include <string>

namespace graspga {

double SearchProgress::evaluate(const Grasp& grasp) {
  ++result_.evaluations;
  if (has_repeated_index(grasp)) return 0.0;
  const double epsilon = evaluator_.epsilon(grasp);
  result_.archive.add(grasp, epsilon);
  if (epsilon > best_epsilon_) {
    best_epsilon_ = epsilon;
    best_grasp_ = grasp;
  }
  return epsilon;
}

bool SearchProgress::finish_generation(int generation, const std::vector<Grasp>& members,
                                       const std::vector<double>& fitness) {
  GenerationReport report;
  report.generation = generation;
  report.evaluations = result_.evaluations;
  report.best_epsilon = best_epsilon_;
  report.mean_fitness =
      std::accumulate(fitness.begin(), fitness.end(), 0.0) / static_cast<double>(fitness.size());
  report.unique_force_closure = result_.archive.size();
  report.best_grasp = best_epsilon_ > 0.0 ? best_grasp_ : members.front();
  result_.generations.push_back(report);
  return !on_generation_ || on_generation_(report);
}

SearchResult SearchProgress::finish(const std::vector<Grasp>& last_members,
                                    const std::vector<double>& fitness, bool stopped) {
  ForceClosureArchive last;
  for (std::size_t i = 0; i < last_members.size(); ++i) last.add(last_members[i], fitness[i]);
  result_.final_population_force_closure = last.size();
  result_.stopped = stopped;
  return std::move(result_);
}

void validate_search_inputs(Eigen::Index num_points, const SearchParameters& parameters) {
  validate_search_parameters(parameters);
  if (num_points < kMinimumPoints) {
    throw std::invalid_argument("point set has " + std::to_string(num_points) +
                                " points; a 4-finger grasp needs at least 4");
  }
}

}  // namespace graspga
