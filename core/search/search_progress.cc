#include "core/search/search_progress.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

namespace graspga {

SearchProgress::SearchProgress(GraspEvaluator& evaluator, const GenerationCallback& on_generation,
                               int threads, std::int64_t budget)
    : batch_(evaluator, threads), on_generation_(on_generation) {
  cache_.reserve(static_cast<std::size_t>(std::clamp<std::int64_t>(budget, 0, 1 << 20)));
}

void SearchProgress::evaluate(const std::vector<Grasp>& members, std::vector<double>& fitness) {
  result_.evaluations += static_cast<std::int64_t>(members.size());
  fitness.assign(members.size(), 0.0);
  misses_.clear();
  for (const Grasp& member : members) {
    if (has_repeated_index(member)) continue;
    const Grasp key = ForceClosureArchive::canonical(member);
    if (cache_.emplace(key, -1.0).second) misses_.push_back(key);  // -1: computed below
  }
  batch_.evaluate(misses_, miss_epsilon_);
  for (std::size_t i = 0; i < misses_.size(); ++i) cache_[misses_[i]] = miss_epsilon_[i];
  result_.distinct_evaluations += static_cast<std::int64_t>(misses_.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (has_repeated_index(members[i])) continue;
    const double epsilon = cache_.at(ForceClosureArchive::canonical(members[i]));
    fitness[i] = epsilon;
    result_.archive.add(members[i], epsilon);
    if (epsilon > best_epsilon_) {
      best_epsilon_ = epsilon;
      best_grasp_ = members[i];
    }
  }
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
  if (num_points < parameters.fingers) {
    throw std::invalid_argument("point set has " + std::to_string(num_points) + " points; a " +
                                std::to_string(parameters.fingers) +
                                "-finger grasp needs at least " +
                                std::to_string(parameters.fingers));
  }
}

}  // namespace graspga
