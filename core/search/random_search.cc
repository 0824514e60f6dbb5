#include "core/random_search.h"

#include <algorithm>

#include "core/search_progress.h"

namespace graspga {

Grasp random_distinct_grasp(int fingers, Eigen::Index num_points, Random& rng) {
  Grasp grasp = Grasp::zeros(fingers);
  const auto n = static_cast<std::size_t>(num_points);
  for (std::size_t i = 0; i < grasp.size(); ++i) {
    std::int32_t candidate;
    do {
      candidate = static_cast<std::int32_t>(rng.uniform_index(n));
    } while (std::find(grasp.begin(), grasp.begin() + static_cast<std::ptrdiff_t>(i), candidate) !=
             grasp.begin() + static_cast<std::ptrdiff_t>(i));
    grasp[i] = candidate;
  }
  return grasp;
}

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
