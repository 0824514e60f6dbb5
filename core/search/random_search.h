#pragma once
/// @file
/// The paper's baseline: random grasps with the GA's evaluation budget.

#include "core/search/search.h"

namespace graspga {

/// Evaluates population x (generations + 1) random grasps of D = parameters.fingers distinct
/// contacts, reported as generations + 1 blocks of `population` (block 0 is "generation 0").
/// @throws std::invalid_argument for invalid parameters or num_points < parameters.fingers.
SearchResult run_random_search(GraspEvaluator& evaluator, Eigen::Index num_points,
                               const SearchParameters& parameters, Random& rng,
                               const GenerationCallback& on_generation = {});

}  // namespace graspga
