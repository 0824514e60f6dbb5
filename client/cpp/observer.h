#pragma once
/// @file
/// Watches every goal of an action on a domain, whoever submitted it, as `ros2 topic echo` would:
/// goal events, status arrays, feedback and results, in arrival order. For monitors and recorders.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "action_msgsPubSubTypes.h"
#include "graspga_client.h"
#include "protocol/fleet.h"

namespace graspga::client {

/// One thing seen on the action's topics.
struct ObservedEvent {
  using Status = ::action_msgs::msg::dds_::GoalStatusArray_;
  using Event = ::graspga_interfaces::msg::dds_::GoalEvent_;
  using FeedbackMessage = ::graspga_interfaces::action::dds_::PlanGrasps_FeedbackMessage_;
  using GoalRequest = ::graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_;
  /// A server's advertised state, or its departure.
  using ServerChange = dds::ServerDirectory::Change;
  std::variant<GoalRequest, Event, Status, FeedbackMessage, ResultMessage, ServerChange> message;
};

/// A participant that only reads: goals submitted from now on (the goal topic is volatile), and
/// results and events already published (transient local) first, then everything live.
class Observer {
 public:
  /// `security_dir`, if not empty, turns on DDS-Security with that identity (docs/security.md);
  /// topics its permissions do not let it read are left out (a `monitor` identity reads status,
  /// feedback and servers only): readable_topics() lists those it reads.
  /// @throws dds::SecurityError if the security directory is bad or refused, std::runtime_error
  ///         if DDS entities cannot be created, std::invalid_argument for a bad action name.
  Observer(int domain, const std::string& action_name = dds::kDefaultActionName,
           const std::string& profile_file = "", const std::string& security_dir = "");
  ~Observer();
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  /// The next event, or nothing within the timeout.
  std::optional<ObservedEvent> next(std::chrono::milliseconds timeout);

  /// True while a server's status writer is matched.
  bool server_available() const;

  /// Every live server's latest advertised state.
  std::vector<::graspga_interfaces::msg::dds_::ServerState_> servers() const;

  /// The DDS topics this observer reads: servers, goal, goal_event, status, feedback and result,
  /// or, when secured, those of them its permissions allow.
  std::vector<std::string> readable_topics() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspga::client
