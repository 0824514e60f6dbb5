#include "core/search/search_types.h"

#include <cmath>
#include <stdexcept>

namespace graspga {

std::string to_string(SearchMethod method) { return enum_name(method, kSearchMethodNames); }
std::string to_string(SelectionScheme scheme) { return enum_name(scheme, kSelectionSchemeNames); }
std::string to_string(MutationScheme scheme) { return enum_name(scheme, kMutationSchemeNames); }

SearchMethod parse_search_method(const std::string& text) {
  return parse_enum<SearchMethod>(text, kSearchMethodNames, "search method");
}

SelectionScheme parse_selection_scheme(const std::string& text) {
  return parse_enum<SelectionScheme>(text, kSelectionSchemeNames, "selection scheme");
}

MutationScheme parse_mutation_scheme(const std::string& text) {
  return parse_enum<MutationScheme>(text, kMutationSchemeNames, "mutation scheme");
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
  if (parameters.fingers < kMinFingers || parameters.fingers > kMaxFingers) {
    throw std::invalid_argument("fingers " + std::to_string(parameters.fingers) + " is outside [" +
                                std::to_string(kMinFingers) + ", " + std::to_string(kMaxFingers) +
                                "]");
  }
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

}  // namespace graspga
