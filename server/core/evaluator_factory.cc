#include "core/evaluator_factory.h"

#include <stdexcept>

#include "core/fast_grasp_evaluator.h"

namespace graspga {

std::string to_string(EvaluatorKind kind) {
  return kind == EvaluatorKind::kQhull ? "qhull" : "fast";
}

EvaluatorKind parse_evaluator_kind(const std::string& text) {
  if (text == "qhull") return EvaluatorKind::kQhull;
  if (text == "fast") return EvaluatorKind::kFast;
  throw std::invalid_argument("unknown evaluator '" + text + "' (expected qhull or fast)");
}

std::unique_ptr<GraspEvaluator> make_evaluator(const GraspProblem& problem, EvaluatorKind kind) {
  if (kind == EvaluatorKind::kQhull) return std::make_unique<QhullGraspEvaluator>(problem);
  return std::make_unique<FastGraspEvaluator>(problem);
}

}  // namespace graspga
