#include "core/quality/evaluator_factory.h"

#include <stdexcept>

#include "core/common/enum_names.h"
#include "core/quality/fast_grasp_evaluator.h"

namespace graspga {

std::string to_string(EvaluatorKind kind) { return enum_name(kind, kEvaluatorKindNames); }

EvaluatorKind parse_evaluator_kind(const std::string& text) {
  return parse_enum<EvaluatorKind>(text, kEvaluatorKindNames, "evaluator");
}

std::unique_ptr<GraspEvaluator> make_evaluator(const GraspProblem& problem, EvaluatorKind kind) {
  if (kind == EvaluatorKind::kQhull) return std::make_unique<QhullGraspEvaluator>(problem);
  return std::make_unique<FastGraspEvaluator>(problem);
}

}  // namespace graspga
