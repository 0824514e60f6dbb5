#pragma once
/// @file
/// "explore": a search for as many distinct force-closure grasps as possible (the paper's own
/// objective) at the GA's evaluation budget, spread over the surface. Force closure is robust to
/// small contact motions, so the neighbours of a force-closure grasp are mostly force closure
/// too; the GA instead spends its budget re-mutating a converged population with uniform jumps.
/// Each generation makes `population` grasps never evaluated before:
///   - with probability kExploreRandomShare, or while nothing is force closure yet, a uniform
///     grasp of 4 distinct points (finds new regions);
///   - otherwise a parent from the force-closure grasps found so far, the best of
///     kExploreTournament uniform picks by epsilon / sqrt(1 + u), u the number of found grasps
///     using its contacts (good grasps in little-explored regions win), with one contact (or
///     two, with probability kExploreSecondMove) moved to one of its kExploreNeighbours nearest
///     points, the less used of two uniform picks.
/// Every grasp evaluated is new, so the budget population x (generations + 1) is spent on
/// distinct evaluations only. Crossover, mutation, selection and scaling settings are unused.

#include <Eigen/Core>

#include "core/search/search.h"

namespace graspga {

inline constexpr int kExploreNeighbours = 12;       ///< Nearest points a contact may move to.
inline constexpr double kExploreRandomShare = 0.1;  ///< Share of uniform grasps per generation.
inline constexpr int kExploreTournament = 3;        ///< Uniform picks per parent; best wins.
inline constexpr double kExploreSecondMove = 0.25;  ///< Probability of moving a second contact.
inline constexpr int kExploreAttempts = 64;         ///< Tries for an unseen grasp per slot.

/// Runs the explore search on the evaluator's point set.
/// @param positions  3 x N positions of the evaluator's points (N >= 4).
/// @throws std::invalid_argument for invalid parameters or N < 4.
SearchResult run_explore_search(GraspEvaluator& evaluator, const Eigen::Matrix3Xd& positions,
                                const SearchParameters& parameters, Random& rng,
                                const GenerationCallback& on_generation = {});

}  // namespace graspga
