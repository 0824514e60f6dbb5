#pragma once
/// @file
/// Choosing a grasp evaluator by name: the Qhull reference or the exact fast one.

#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "core/quality/grasp_evaluator.h"

namespace graspga {

/// Which GraspEvaluator computes epsilon. Both give the same epsilon (to ~1e-13).
enum class EvaluatorKind {
  kQhull,  ///< QhullGraspEvaluator: a full Qhull hull per grasp ("qhull").
  kFast,   ///< FastGraspEvaluator: containment test + expanding polytope ("fast").
};

/// Names of the evaluators, in enumerator order.
inline constexpr std::array<std::string_view, 2> kEvaluatorKindNames = {"qhull", "fast"};

/// "qhull" / "fast".
std::string to_string(EvaluatorKind kind);

/// Parses "qhull" or "fast". @throws std::invalid_argument naming the value and the accepted ones.
EvaluatorKind parse_evaluator_kind(const std::string& text);

/// A new evaluator of the given kind. @param problem  must outlive the evaluator.
std::unique_ptr<GraspEvaluator> make_evaluator(const GraspProblem& problem, EvaluatorKind kind);

}  // namespace graspga
