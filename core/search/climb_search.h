#pragma once
/// @file
/// "climb": a search for the best grasp at the GA's evaluation budget, by hill climbing over
/// neighbouring points with restarts. Epsilon changes smoothly as a contact slides over the
/// surface, so a grasp can be improved one contact at a time; the GA's uniform mutations cannot
/// make such small steps.
///   - Generation 0 is `population` uniform grasps.
///   - kClimbWalkers walkers each hold a force-closure grasp and try its single-contact moves
///     (each contact to each of its kClimbNeighbours nearest points), in a seeded random order,
///     sharing (1 - kClimbUniformShare) of each generation (20 moves each at population 100).
///     A walker moves to the best of the moves tried in a generation when it beats its grasp
///     (and tries every move of the new grasp).
///   - A walker that has tried every move of its grasp without improvement stands on a local
///     optimum (LocalOptima keeps the kClimbElite best distinct ones). It restarts at a "kick"
///     of an elite optimum drawn uniformly (two contacts moved to points among their
///     kClimbKickNeighbours nearest) with probability kClimbKickShare, and otherwise at the best
///     force-closure grasp among the uniform ones not yet climbed from. An optimum whose kicks
///     have climbed back to optima found before kClimbTabuReturns times is retired: kicking the
///     best grasp alone stalled runs at one optimum once its kicks all led back to it.
///   - The rest of each generation (at least kClimbUniformShare) is uniform grasps: new
///     regions, and restart points.
/// Grasps evaluated before are never evaluated again (their fitness is remembered), so the
/// budget population x (generations + 1) is spent on distinct grasps, as explore's is.
/// Crossover, mutation, selection and scaling settings are unused.

#include <Eigen/Core>

#include "core/search/search.h"

namespace graspga {

inline constexpr int kClimbNeighbours = 16;        ///< Nearest points a contact may move to.
inline constexpr int kClimbWalkers = 4;            ///< Climbs in progress at once.
inline constexpr double kClimbUniformShare = 0.2;  ///< Least share of uniform grasps a generation.
inline constexpr int kClimbKickNeighbours = 48;    ///< Reach of a restart's two moved contacts.
inline constexpr double kClimbKickShare = 0.5;     ///< Restarts that kick an elite optimum.
inline constexpr int kClimbElite = 8;              ///< Best distinct local optima kicked from.
inline constexpr int kClimbTabuReturns = 4;        ///< Returns to known optima that retire one.

/// Runs the climb search on the evaluator's point set.
/// @param positions  3 x N positions of the evaluator's points (N >= D).
/// @throws std::invalid_argument for invalid parameters or too few points.
SearchResult run_climb_search(GraspEvaluator& evaluator, const Eigen::Matrix3Xd& positions,
                              const SearchParameters& parameters, Random& rng,
                              const GenerationCallback& on_generation = {});

}  // namespace graspga
