#pragma once
/// @file
/// ROS 2 action status and cancel codes as graspga uses them on the wire, their names, and
/// wall-clock stamps.

#include <cstdint>

#include "builtin_interfaces.h"

namespace graspga::dds {

/// ROS 2 action_msgs/GoalStatus codes.
inline constexpr std::int8_t kStatusUnknown = 0;
inline constexpr std::int8_t kStatusAccepted = 1;
inline constexpr std::int8_t kStatusExecuting = 2;
inline constexpr std::int8_t kStatusCanceling = 3;
inline constexpr std::int8_t kStatusSucceeded = 4;
inline constexpr std::int8_t kStatusCanceled = 5;
inline constexpr std::int8_t kStatusAborted = 6;

/// "unknown", "accepted", "executing", "canceling", "succeeded", "canceled" or "aborted" (any
/// other code is "unknown").
const char* status_name(std::int8_t status);

/// ROS 2 action_msgs/CancelGoal return codes.
inline constexpr std::int8_t kCancelErrorNone = 0;
inline constexpr std::int8_t kCancelErrorRejected = 1;
inline constexpr std::int8_t kCancelErrorUnknownGoal = 2;
inline constexpr std::int8_t kCancelErrorGoalTerminated = 3;

/// The wall-clock time as a ROS 2 builtin_interfaces/Time.
builtin_interfaces::msg::dds_::Time_ now_stamp();

}  // namespace graspga::dds
