#include "core/search/search.h"

#include <stdexcept>

#include "core/search/climb_search.h"
#include "core/search/explore_search.h"
#include "core/search/genetic_algorithm.h"
#include "core/search/random_search.h"

namespace graspga {

SearchResult run_search(GraspEvaluator& evaluator, const PointSet& points,
                        const SearchParameters& parameters, Random& rng,
                        const GenerationCallback& on_generation) {
  if (parameters.method == SearchMethod::kExplore) {
    return run_explore_search(evaluator, points.positions, parameters, rng, on_generation);
  }
  if (parameters.method == SearchMethod::kClimb) {
    return run_climb_search(evaluator, points.positions, parameters, rng, on_generation);
  }
  return run_search(evaluator, points.size(), parameters, rng, on_generation);
}

SearchResult run_search(GraspEvaluator& evaluator, Eigen::Index num_points,
                        const SearchParameters& parameters, Random& rng,
                        const GenerationCallback& on_generation) {
  switch (parameters.method) {
    case SearchMethod::kGeneticAlgorithm:
      return run_genetic_algorithm(evaluator, num_points, parameters, rng, on_generation);
    case SearchMethod::kRandomSearch:
      return run_random_search(evaluator, num_points, parameters, rng, on_generation);
    case SearchMethod::kExplore:
    case SearchMethod::kClimb:
      break;
  }
  throw std::invalid_argument("search method '" + to_string(parameters.method) +
                              "' needs the point positions");
}

}  // namespace graspga
