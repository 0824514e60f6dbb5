#include "core/search/random_search.h"

#include <algorithm>

#include "core/search/search_progress.h"

namespace graspga {

SearchResult run_random_search(GraspEvaluator& evaluator, Eigen::Index num_points,
                               const SearchParameters& parameters, Random& rng,
                               const GenerationCallback& on_generation) {
  validate_search_inputs(num_points, parameters);
  const auto size = static_cast<std::size_t>(parameters.population);
  SearchProgress progress(evaluator, on_generation, resolve_threads(parameters.threads),
                          parameters.evaluation_budget());
  std::vector<Grasp> block(size);
  std::vector<double> fitness(size);
  bool go_on = true;
  int generation = 0;
  for (; go_on && generation <= parameters.generations; ++generation) {
    for (std::size_t i = 0; i < size; ++i)
      block[i] = random_distinct_grasp(parameters.fingers, num_points, rng);
    progress.evaluate(block, fitness);
    go_on = progress.finish_generation(generation, block, fitness);
  }
  return progress.finish(block, fitness, generation <= parameters.generations);
}

}  // namespace graspga
