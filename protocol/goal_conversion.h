#pragma once
/// @file
/// Translation between the IDL types of the wire contract and the core's types, with the
/// validation that decides whether a goal is accepted (every rejection names its reason). The
/// request parameters are read and written field by field from the table of
/// core/request/plan_parameters.h, through accessors generated from the IDL.

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/point_set.h"
#include "core/request/plan_parameters.h"
#include "core/request/run_record.h"
#include "graspga.h"
#include "protocol/status.h"
#include "protocol/uuid.h"

namespace graspga::dds {

namespace wire = ::graspga_interfaces::msg::dds_;
namespace wire_action = ::graspga_interfaces::action::dds_;

/// A goal as the server runs it: validated, in core types.
struct PlanRequest {
  std::string object_name;
  std::string object_source;
  PointSet points;  ///< Normals empty (0 columns) when they must be estimated.
  bool normals_given = true;
  PlanParameters parameters;  ///< The goal's wire fields; the others keep their defaults.
};

/// Limits the server applies to goals.
struct GoalLimits {
  std::size_t max_points = 2'000'000;
};

/// The wire paths ("group.member") of the goal's parameter members, in IDL order.
std::vector<std::string> wire_parameter_paths();

/// The request parameters a goal carries: every table field with a wire path, checked against
/// its range or choices. Only an empty string takes a field's default; numbers are taken as
/// they are (a zero population is rejected, a zero top-k asks for no grasps).
/// @throws FieldError naming the first bad field.
PlanParameters parameters_from_goal(const wire_action::PlanGrasps_Goal_& goal);

/// Writes every wire field of `parameters` into the goal.
void write_parameters(const PlanParameters& parameters, wire_action::PlanGrasps_Goal_& goal);

/// Validates a goal and converts it. Normals, when given, are normalized (a zero one rejects).
/// @throws std::invalid_argument with the rejection reason: positions not a multiple of 3,
///         fewer than 4 points, more than max_points, NaN/inf, normals count not matching,
///         zero normals, or a parameter outside its range (FieldError, "NAME: ...").
PlanRequest to_plan_request(const wire_action::PlanGrasps_Goal_& goal, const GoalLimits& limits);

/// The same, freeing the goal's positions and normals as they are converted (its other
/// members stay as they were): a 10^6-point goal is then held about once, not twice.
PlanRequest to_plan_request(wire_action::PlanGrasps_Goal_&& goal, const GoalLimits& limits);

/// A 64-bit digest of what a goal asks for: its client, object and every request field; not
/// the server it names nor its epoch, which change when the goal moves. A server tells a goal
/// sent again from another goal that reuses its id by it (docs/dds-contract.md, "Delivery").
std::uint64_t goal_fingerprint(const wire_action::PlanGrasps_Goal_& goal);

/// Fills a wire goal (the client side of to_plan_request()). Empty normals (0 columns) ask the
/// server to estimate them.
wire_action::PlanGrasps_Goal_ make_goal(const std::string& object_name,
                                        const std::string& object_source,
                                        const Eigen::Matrix3Xd& positions,
                                        const Eigen::Matrix3Xd& normals,
                                        const PlanParameters& parameters);

/// The same from flat x y z arrays (3 N numbers each), which the goal takes over: a caller
/// holding its points in another layout (numpy) copies them once, not twice.
wire_action::PlanGrasps_Goal_ make_goal(const std::string& object_name,
                                        const std::string& object_source,
                                        std::vector<double> positions, std::vector<double> normals,
                                        const PlanParameters& parameters);

/// A grasp with its contacts for the wire.
wire::Grasp_ to_wire_grasp(const GraspRecord& grasp);
/// Back from the wire; the measures `asked` for are set from the wire's figures.
GraspRecord from_wire_grasp(const wire::Grasp_& grasp, const MeasureParameters& asked = {});

/// One generation's stats for the wire and back.
wire::GenerationStats_ to_wire_stats(const GenerationReport& report);
GenerationReport from_wire_stats(const wire::GenerationStats_& stats);

/// Feedback of one generation; the best grasp's contacts are looked up in `points`.
wire_action::PlanGrasps_Feedback_ make_feedback(const GenerationReport& report,
                                                const PointSet& points, double elapsed_s);

/// What a run record needs of a goal: the object's name, source and size, and the parameters.
struct GoalSummary {
  std::string object_name;
  std::string object_source;
  Eigen::Index num_points = 0;
  PlanParameters parameters;
};

/// @throws FieldError as parameters_from_goal().
GoalSummary summarize_goal(const wire_action::PlanGrasps_Goal_& goal);

/// The goal's wire fields as sent, unchecked (for monitors, which also see goals that will be
/// rejected), in table order.
std::vector<std::pair<const RequestField*, FieldValue>> goal_field_values(
    const wire_action::PlanGrasps_Goal_& goal);

/// The run record of a result of the goal summarized by `goal`.
RunRecord run_record_from_result(const GoalSummary& goal,
                                 const wire_action::PlanGrasps_Result_& result, bool stopped);
/// @throws FieldError as parameters_from_goal().
RunRecord run_record_from_result(const wire_action::PlanGrasps_Goal_& goal,
                                 const wire_action::PlanGrasps_Result_& result, bool stopped);

}  // namespace graspga::dds
