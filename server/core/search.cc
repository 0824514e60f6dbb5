#include "core/search.h"

#include <cmath>
#include <stdexcept>

#include "core/explore_search.h"
#include "core/genetic_algorithm.h"
#include "core/random_search.h"

namespace graspga {

std::string to_string(SearchMethod method) {
  switch (method) {
    case SearchMethod::kGeneticAlgorithm:
      return "ga";
    case SearchMethod::kRandomSearch:
      return "random";
    case SearchMethod::kExplore:
      return "explore";
  }
  return "ga";
}

std::string to_string(MutationScheme scheme) {
  return scheme == MutationScheme::kGAlib ? "galib" : "gene";
}

std::string to_string(SelectionScheme scheme) {
  switch (scheme) {
    case SelectionScheme::kPaper:
      return "paper";
    case SelectionScheme::kRankProportional:
      return "rank";
    case SelectionScheme::kTournament:
      return "tournament";
  }
  return "paper";
}

SearchMethod parse_search_method(const std::string& text) {
  if (text == "ga") return SearchMethod::kGeneticAlgorithm;
  if (text == "random") return SearchMethod::kRandomSearch;
  if (text == "explore") return SearchMethod::kExplore;
  throw std::invalid_argument("unknown search method '" + text +
                              "' (expected ga, random or explore)");
}

MutationScheme parse_mutation_scheme(const std::string& text) {
  if (text == "galib") return MutationScheme::kGAlib;
  if (text == "gene") return MutationScheme::kPerGene;
  throw std::invalid_argument("unknown mutation scheme '" + text + "' (expected galib or gene)");
}

SelectionScheme parse_selection_scheme(const std::string& text) {
  if (text == "paper") return SelectionScheme::kPaper;
  if (text == "rank") return SelectionScheme::kRankProportional;
  if (text == "tournament") return SelectionScheme::kTournament;
  throw std::invalid_argument("unknown selection scheme '" + text +
                              "' (expected paper, rank or tournament)");
}

namespace {

void require_probability(double p, const std::string& name) {
  if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
    throw std::invalid_argument(name + " probability " + std::to_string(p) + " is outside [0, 1]");
  }
}

}  // namespace

void validate_search_parameters(const SearchParameters& parameters) {
  if (parameters.population < 2) {
    throw std::invalid_argument("population " + std::to_string(parameters.population) +
                                " is below 2");
  }
  if (parameters.generations < 1) {
    throw std::invalid_argument("generations " + std::to_string(parameters.generations) +
                                " is below 1");
  }
  require_probability(parameters.crossover_probability, "crossover");
  require_probability(parameters.mutation_probability, "mutation");
  if (parameters.threads < 0 || parameters.threads > 1024) {
    throw std::invalid_argument("threads " + std::to_string(parameters.threads) +
                                " is outside [0, 1024]");
  }
  if (!(parameters.linear_scaling_multiplier > 1.0) ||
      !std::isfinite(parameters.linear_scaling_multiplier)) {
    throw std::invalid_argument("linear scaling multiplier " +
                                std::to_string(parameters.linear_scaling_multiplier) +
                                " is not above 1");
  }
}

SearchResult run_search(GraspEvaluator& evaluator, const PointSet& points,
                        const SearchParameters& parameters, Random& rng,
                        const GenerationCallback& on_generation) {
  if (parameters.method == SearchMethod::kExplore) {
    return run_explore_search(evaluator, points.positions, parameters, rng, on_generation);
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
      break;
  }
  throw std::invalid_argument("search method 'explore' needs the point positions");
}

}  // namespace graspga
