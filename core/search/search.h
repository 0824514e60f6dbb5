#pragma once
/// @file
/// run_search(): runs the search a SearchParameters names (search_types.h has the vocabulary).

#include "core/geometry/point_set.h"
#include "core/search/search_types.h"

namespace graspga {

/// Runs parameters.method on the evaluator's point set `points` (the explore and climb
/// searches move contacts to nearby points, so they need the positions).
/// @throws std::invalid_argument for invalid parameters or fewer than 4 points.
SearchResult run_search(GraspEvaluator& evaluator, const PointSet& points,
                        const SearchParameters& parameters, Random& rng,
                        const GenerationCallback& on_generation = {});

/// Runs parameters.method knowing only the size of the evaluator's point set.
/// @throws std::invalid_argument as above, and for the explore and climb methods, which
///         need positions.
SearchResult run_search(GraspEvaluator& evaluator, Eigen::Index num_points,
                        const SearchParameters& parameters, Random& rng,
                        const GenerationCallback& on_generation = {});

}  // namespace graspga
