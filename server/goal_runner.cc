#include "server/goal_runner.h"

#include <chrono>

#include "core/geometry/normal_estimation.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/planner.h"
#include "hand/fitting/grasp_hand_fit.h"
#include "hand/model/bundled_hands.h"

namespace graspga::dds {

namespace wire_action = ::graspga_interfaces::action::dds_;

const hand::HandModel* goal_hand(const PlanParameters& parameters) {
  if (parameters.hand_name == "none") return nullptr;
  const std::string& name = parameters.hand_name;
  if (name.find('/') != std::string::npos || name.find('.') != std::string::npos) {
    throw FieldError("hand", "'" + name + "' is a file; a server takes bundled hands only");
  }
  const hand::HandModel* model = nullptr;
  try {
    model = &hand::bundled_hand(name);
  } catch (const hand::HandModelError& error) {
    throw FieldError("hand", error.what());
  }
  hand::check_hand_fingers(*model, parameters);
  return model;
}

wire_action::PlanGrasps_ResultMessage_ run_goal(BookGoal& goal, EvaluatorKind evaluator,
                                                const GoalObserver& observer) {
  const FeedbackSink& send_feedback = observer.feedback;
  const auto& cancel_reason = observer.cancel_reason;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  PlanRequest& request = goal.request;
  const PlanParameters& parameters = request.parameters;
  SearchParameters search = parameters.search;
  search.threads = 1;  // goals run in parallel on the --workers threads, one thread each
  wire_action::PlanGrasps_ResultMessage_ message;
  message.goal_id().uuid(goal.id);
  try {
    // The problem takes the points over (the goal drops them when it finishes anyway).
    PointSet points = std::move(request.points);
    if (!request.normals_given) points.normals = estimate_inward_normals(points.positions);
    const GraspProblem problem(std::move(points), parameters.contact_model);
    if (observer.started) observer.started(problem);
    const hand::HandModel* hand_model = goal_hand(parameters);
    const HandFit fit_hand =
        hand_model ? hand::grasp_hand_fit(*hand_model, problem.points(), parameters) : HandFit{};
    Random rng(search.seed);
    bool timed_out = false;
    wire_action::PlanGrasps_FeedbackMessage_ feedback;
    feedback.goal_id().uuid(goal.id);
    auto publish = [&](const GenerationReport& report) {
      feedback.feedback(make_feedback(report, problem.points(), elapsed()));
      feedback.feedback().stamp(now_stamp());
      send_feedback(feedback);
    };
    const SearchResult result =
        goal.cancel_requested
            ? SearchResult{}
            : plan_search(
                  problem, search, parameters.hand, evaluator, rng,
                  [&](const GenerationReport& report) {
                    bool go_on = true;
                    if (goal.cancel_requested) go_on = false;
                    if (parameters.time_limit_s > 0.0 && elapsed() >= parameters.time_limit_s) {
                      timed_out = true;
                      go_on = false;
                    }
                    if (report.generation % parameters.feedback_every == 0 ||
                        report.generation == search.generations || !go_on) {
                      publish(report);
                    }
                    return go_on;
                  });
    // The measures (seconds a grasp for L-infinity volumes) stop on a cancel or the time limit.
    const RunRecord record = make_run_record(
        request.object_name, request.object_source, problem, parameters, result, elapsed(),
        [&] {
          if (goal.cancel_requested) return false;
          if (parameters.time_limit_s > 0.0 && elapsed() >= parameters.time_limit_s) {
            timed_out = true;
            return false;
          }
          return true;
        },
        fit_hand, hand_model ? hand_model->name() : "");
    auto& out = message.result();
    out.frame_id(parameters.frame_id);
    out.unit(to_string(parameters.unit));
    for (const GraspRecord& grasp : record.grasps) out.grasps().push_back(to_wire_grasp(grasp));
    for (const GenerationReport& g : record.generations)
      out.generations().push_back(to_wire_stats(g));
    out.evaluations(record.evaluations);
    out.unique_force_closure(static_cast<std::uint32_t>(record.unique_force_closure));
    out.final_population_force_closure(
        static_cast<std::uint32_t>(record.final_population_force_closure));
    out.elapsed_s(record.elapsed_s);
    out.centroid(
        {problem.frame().centroid.x(), problem.frame().centroid.y(), problem.frame().centroid.z()});
    out.torque_scale(problem.frame().torque_scale);
    if (record.hand_fits) {
      out.hand_tried(static_cast<std::int32_t>(record.hand_fits->tried));
      out.hand_fitted(static_cast<std::int32_t>(record.hand_fits->fitted));
    }
    if (!request.normals_given) {
      const auto& n = problem.points().normals;
      out.estimated_normals(std::vector<double>(n.data(), n.data() + n.size()));
    }
    const std::string summary = std::to_string(record.unique_force_closure) +
                                " unique force-closure grasps in " +
                                std::to_string(record.evaluations) + " evaluations";
    if (goal.cancel_requested) {
      message.status(kStatusCanceled);
      out.message(cancel_reason() + " after " + std::to_string(record.generations.size()) +
                  " generations: " + summary);
    } else if (timed_out) {
      message.status(kStatusAborted);
      out.message("time limit of " + std::to_string(parameters.time_limit_s) + " s reached after " +
                  std::to_string(record.generations.size()) + " generations: " + summary);
    } else {
      message.status(kStatusSucceeded);
      out.message(summary);
    }
  } catch (const std::exception& error) {
    message.status(kStatusAborted);
    message.result().message(error.what());
    message.result().elapsed_s(elapsed());
  }
  return message;
}

}  // namespace graspga::dds
