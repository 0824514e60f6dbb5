#pragma once
/// @file
/// Translation between the IDL types of the wire contract and the core's types, with the
/// validation that decides whether a goal is accepted (every rejection names its reason).

#include <array>
#include <cstdint>
#include <string>

#include "core/contact_model.h"
#include "core/point_set.h"
#include "core/search.h"
#include "graspga.h"
#include "io/run_json.h"

namespace graspga::dds {

using Uuid = std::array<std::uint8_t, 16>;
namespace wire = ::graspga::msg::dds_;
namespace wire_action = ::graspga::action::dds_;

/// A random version-4 UUID (from std::random_device).
Uuid make_uuid();
/// 8-4-4-4-12 lowercase hex.
std::string to_string(const Uuid& uuid);
/// Parses the 8-4-4-4-12 hex form. @throws std::invalid_argument naming the text.
Uuid parse_uuid(const std::string& text);
bool is_zero(const Uuid& uuid);

/// A goal as the server runs it: validated, in core types.
struct PlanRequest {
  std::string object_name;
  std::string object_source;
  PointSet points;  ///< Normals empty (0 columns) when they must be estimated.
  bool normals_given = true;
  ContactModel contact_model;
  SearchParameters search;
  std::size_t top_k = 20;
  int feedback_every = 1;
  double time_limit_s = 0.0;  ///< 0: none.
};

/// Limits the server applies to goals.
struct GoalLimits {
  std::size_t max_points = 2'000'000;
};

/// Validates a goal and converts it. Normals, when given, are normalized (a zero one rejects).
/// @throws std::invalid_argument with the rejection reason: positions not a multiple of 3,
///         fewer than 4 points, more than max_points, NaN/inf, normals count not matching,
///         zero normals, population < 2, generations < 1, probabilities outside [0, 1],
///         half-angle outside (0, 90), cone edges outside [3, 64], unknown method, metric or
///         selection, negative top-k, feedback_every < 1, negative time limit.
PlanRequest to_plan_request(const wire_action::PlanGrasps_Goal_& goal, const GoalLimits& limits);

/// Fills a wire goal from core types (the client side of to_plan_request()). Empty normals
/// (0 columns) ask the server to estimate them.
wire_action::PlanGrasps_Goal_ make_goal(const std::string& object_name,
                                        const std::string& object_source,
                                        const Eigen::Matrix3Xd& positions,
                                        const Eigen::Matrix3Xd& normals,
                                        const ContactModel& contact_model,
                                        const SearchParameters& search, std::size_t top_k,
                                        int feedback_every, double time_limit_s);

/// A grasp with its contacts for the wire.
wire::Grasp_ to_wire_grasp(const GraspRecord& grasp);
/// Back from the wire.
GraspRecord from_wire_grasp(const wire::Grasp_& grasp);

/// One generation's stats for the wire and back.
wire::GenerationStats_ to_wire_stats(const GenerationReport& report);
GenerationReport from_wire_stats(const wire::GenerationStats_& stats);

/// Feedback of one generation; the best grasp's contacts are looked up in `points`.
wire_action::PlanGrasps_Feedback_ make_feedback(const GenerationReport& report,
                                                const PointSet& points, double elapsed_s);

/// The run record a client writes from the goal it sent and the result it got.
/// `object_name`/`source` and `num_points` come from the goal.
RunRecord run_record_from_result(const wire_action::PlanGrasps_Goal_& goal,
                                 const wire_action::PlanGrasps_Result_& result, bool stopped);

}  // namespace graspga::dds

namespace graspga::dds {

/// ROS 2 action_msgs/GoalStatus codes.
inline constexpr std::int8_t kStatusUnknown = 0;
inline constexpr std::int8_t kStatusAccepted = 1;
inline constexpr std::int8_t kStatusExecuting = 2;
inline constexpr std::int8_t kStatusCanceling = 3;
inline constexpr std::int8_t kStatusSucceeded = 4;
inline constexpr std::int8_t kStatusCanceled = 5;
inline constexpr std::int8_t kStatusAborted = 6;

/// ROS 2 action_msgs/CancelGoal return codes.
inline constexpr std::int8_t kCancelErrorNone = 0;
inline constexpr std::int8_t kCancelErrorRejected = 1;
inline constexpr std::int8_t kCancelErrorUnknownGoal = 2;
inline constexpr std::int8_t kCancelErrorGoalTerminated = 3;

/// The wall-clock time as a ROS 2 builtin_interfaces/Time.
builtin_interfaces::msg::dds_::Time_ now_stamp();

}  // namespace graspga::dds
