#pragma once
/// @file
/// The best grasp of a point set, certified without evaluating every grasp (docs/optimality.md,
/// "Certify"): a branch and bound over ascending D-subsets that prunes every subset none of
/// whose completions can reach the best epsilon found so far, with a proven upper bound on
/// every grasp not yet examined while it runs. Honours hand and scene constraints, 3 to 5
/// fingers, both metrics and any cone_edges; the same result for any number of threads.

#include <cstdint>
#include <functional>

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/archive.h"
#include "core/search/hand_constraints.h"

namespace graspga {

/// What a certifying pass does.
struct CertifyParameters {
  int fingers = kDefaultFingers;
  int threads = 1;
  /// Unit directions u of wrench space whose support functions bound epsilon (a multiple of
  /// 64, at least 64): the 12 axes, then quasi-random ones from `seed`.
  int directions = 256;
  std::uint64_t seed = 1;
  /// The epsilon of a known grasp (a search's best; 0: none): the pass starts pruning at it.
  /// It only changes the work, never the result.
  double start_threshold = 0.0;
  HandConstraints constraints;  ///< Grasps that break them are neither examined nor reported.
  EvaluatorKind evaluator = EvaluatorKind::kFast;
};

/// Progress of a pass, and its outcome.
struct CertifyReport {
  ArchivedGrasp best{Grasp(), 0.0};  ///< The best grasp examined (epsilon 0: none yet).
  /// No grasp left to examine has an epsilon above this (a support-function bound); once it is
  /// at most best.epsilon, best is the optimum.
  double upper_bound = 0.0;
  double closed_share = 0.0;    ///< Share of the C(N', D) grasps examined or ruled out.
  std::int64_t grasps = 0;      ///< C(N', D), N' the points the constraints allow.
  std::int64_t candidates = 0;  ///< Grasps no bound ruled out: force-closure tested.
  std::int64_t evaluated = 0;   ///< Of those, force closure: epsilon computed.
  bool certified = false;       ///< The whole space is closed: best is the optimum.
};

/// Called from the calling thread about every 200 ms and at the end; return false to stop
/// (the result then holds the best so far and the bound on the rest).
using CertifyProgress = std::function<bool(const CertifyReport&)>;

/// Runs the pass. @throws std::invalid_argument if fingers is outside [kMinFingers,
/// kMaxFingers], the constraints leave fewer than D points or are invalid, threads < 1, or
/// directions is not a positive multiple of 64.
CertifyReport certify_search(const GraspProblem& problem, const CertifyParameters& parameters,
                             const CertifyProgress& progress = {});

/// The support function h_p(u) = max over point p's m edge wrenches w of u . w, for each of
/// `directions` (6 x K) and each point (K x N, column p): what certify_search bounds with.
Eigen::MatrixXd point_supports(const GraspProblem& problem, const Eigen::MatrixXd& directions);

/// The K unit directions certify_search uses: +-e_1..6, then normalized Gaussian vectors.
Eigen::MatrixXd certify_directions(int count, std::uint64_t seed);

}  // namespace graspga
