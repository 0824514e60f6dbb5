#pragma once
/// @file
/// What a worker does with one goal: estimates normals if none came, runs the search it asks
/// for (checking for cancel and the time limit every generation, streaming feedback), and makes
/// its result message. No DDS entity of its own: feedback goes to a callback.

#include <functional>

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/request/plan_parameters.h"
#include "hand/model/hand_model.h"
#include "server/goal_book.h"

namespace graspga::dds {

using FeedbackSink =
    std::function<void(const graspga_interfaces::action::dds_::PlanGrasps_FeedbackMessage_&)>;

/// Where a running goal reports: its feedback, the problem it runs on once its points' normals
/// are known (empty: not told), and the words of a cancel.
struct GoalObserver {
  FeedbackSink feedback;
  std::function<void(const GraspProblem&)> started;
  std::function<std::string()> cancel_reason;
};

/// The bundled hand a goal asks for (hand_model), or nullptr for none; checked when the goal
/// arrives, so that a wrong hand is refused rather than run.
/// @throws FieldError "hand: ..." for a hand file (a server reads no client's files), a name of
///         no bundled hand, or a hand whose fingers are not the goal's.
const hand::HandModel* goal_hand(const PlanParameters& parameters);

/// Runs `goal` (its request is consumed) and returns its result: succeeded; canceled once
/// goal.cancel_requested is set (with `cancel_reason()`'s words and what was found so far);
/// aborted at its time limit or when the search fails. Feedback goes to observer.feedback every
/// `feedback_every` generations and at the last.
graspga_interfaces::action::dds_::PlanGrasps_ResultMessage_ run_goal(BookGoal& goal,
                                                                     EvaluatorKind evaluator,
                                                                     const GoalObserver& observer);

}  // namespace graspga::dds
