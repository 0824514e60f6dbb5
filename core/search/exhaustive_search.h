#pragma once
/// @file
/// Every D-finger grasp of a point set, evaluated: the certified best epsilon and its grasp, the
/// exact number of force-closure grasps and the distribution of their epsilon. What the
/// searches are measured against (docs/optimality.md).

#include <cstdint>
#include <functional>
#include <vector>

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/archive.h"

namespace graspga {

/// What an exhaustive pass does.
struct ExhaustiveParameters {
  int fingers = kDefaultFingers;  ///< D: C(N, D) grasps are evaluated.
  int threads = 1;                ///< Workers, each taking one first index at a time.
  int top_k = 100;                ///< Best grasps kept.
  /// Keep every force-closure grasp's epsilon (8 bytes each) for exact quantiles. Without it,
  /// a grasp whose epsilon bound rules it out of the top_k is counted but not evaluated.
  bool distribution = true;
  EvaluatorKind evaluator = EvaluatorKind::kFast;
};

/// The outcome of an exhaustive pass. Identical for any number of threads, except how the
/// force-closure grasps split into evaluated and pruned when the bound prunes.
struct ExhaustiveResult {
  std::int64_t grasps = 0;         ///< C(N, D): every grasp of D distinct points.
  std::int64_t force_closure = 0;  ///< How many of them are force closure: exact.
  std::int64_t evaluated = 0;      ///< Force-closure grasps whose epsilon was computed.
  std::int64_t pruned = 0;         ///< force_closure - evaluated: ruled out by their bound.
  /// The top_k grasps by epsilon, best first; equal epsilons by ascending indices. best[0] is
  /// the certified optimum.
  std::vector<ArchivedGrasp> best;
  /// With ExhaustiveParameters::distribution: every force-closure epsilon, ascending.
  std::vector<double> epsilons;
};

/// Progress of a pass: grasps done of the total. Called from the calling thread only, every
/// 200 ms or so, and once at the end with done == total.
using ExhaustiveProgress = std::function<void(std::int64_t done, std::int64_t total)>;

/// Evaluates every D-subset of the problem's points on `threads` threads.
/// @throws std::invalid_argument if fingers is outside [kMinFingers, kMaxFingers], the point set
///         has fewer than D points, C(N, D) exceeds 2^62, threads < 1 or top_k < 1.
ExhaustiveResult exhaustive_search(const GraspProblem& problem,
                                   const ExhaustiveParameters& parameters,
                                   const ExhaustiveProgress& progress = {});

/// An upper bound of epsilon of any grasp with these points' contacts, from 12 numbers a point
/// (the largest +-coordinate of its edge wrenches). See exhaustive_search.cc for the proof.
class EpsilonBound {
 public:
  explicit EpsilonBound(const GraspProblem& problem);
  /// >= epsilon(grasp), under the problem's metric.
  double operator()(const Grasp& grasp) const;

 private:
  std::vector<double> extremes_;  // 12 per point: max over edges of w_k and of -w_k, k < 6
  bool linf_;
};

/// C(n, k), or -1 past 2^62.
std::int64_t binomial(std::int64_t n, int k);

/// The p-quantile (0 <= p <= 1) of ascending values by linear interpolation between closest
/// ranks (numpy's default). @throws std::invalid_argument for no values or p outside [0, 1].
double quantile(const std::vector<double>& ascending, double p);

}  // namespace graspga
