#pragma once
/// @file
/// The server's end of the ROS 2 action protocol (docs/ros2.md): the send_goal, cancel_goal and
/// get_result services' request readers and reply writers, and the node announcement that lists
/// every endpoint of the server's participant, so that `ros2 action list` and `ros2 node list`
/// see it. Only entities and writes: what to answer is the server's.

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <string>

#include "action_msgsPubSubTypes.h"
#include "graspgaPubSubTypes.h"
#include "protocol/participant.h"
#include "protocol/ros2_services.h"
#include "protocol/take_listener.h"

namespace graspga::dds {

using RosCancelRequest = action_msgs::srv::dds_::CancelGoal_Request_;
using RosCancelResponse = action_msgs::srv::dds_::CancelGoal_Response_;
using RosResultRequest = graspga_interfaces::action::dds_::PlanGrasps_GetResult_Request_;
using RosResultResponse = graspga_interfaces::action::dds_::PlanGrasps_GetResult_Response_;
using RosGoalRequest = graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_;

class RosEndpoints {
 public:
  struct Callbacks {
    std::function<void(RosGoalRequest&&, const eprosima::fastdds::dds::SampleInfo&)> send_goal;
    std::function<void(RosCancelRequest&&, const eprosima::fastdds::dds::SampleInfo&)> cancel_goal;
    std::function<void(RosResultRequest&&, const eprosima::fastdds::dds::SampleInfo&)> get_result;
    std::function<void()> reply_deliverable;  ///< A queued reply's reader matched: flush().
  };

  /// Makes the services' endpoints and announces the node ns/name with them and with
  /// `topic_writers` (the action's feedback and status writers).
  /// @throws SecurityError if the participant's permissions leave ROS 2's topics out.
  RosEndpoints(Participant& participant, const std::string& action_name, RosGraphLayout layout,
               const std::string& node_namespace, const std::string& node_name,
               const std::vector<eprosima::fastdds::dds::DataWriter*>& topic_writers,
               Callbacks callbacks);

  void reply_send_goal(const RosRequestId& to, bool accepted,
                       const builtin_interfaces::msg::dds_::Time_& stamp);
  void reply_cancel(const RosRequestId& to, const RosCancelResponse& reply);
  void reply_result(const RosRequestId& to, const RosResultResponse& reply);
  /// Writes replies whose client's reply reader matched since; those that waited 5 s are
  /// dropped, as rmw_fastrtps's server gives up. Returns how many were dropped.
  int flush();

 private:
  Callbacks callbacks_;
  TakeListener<RosGoalRequest> goal_listener_;
  TakeListener<RosCancelRequest> cancel_listener_;
  TakeListener<RosResultRequest> result_listener_;
  RosReplyWriter send_goal_replies_;
  RosReplyWriter cancel_goal_replies_;
  RosReplyWriter get_result_replies_;
  std::unique_ptr<RosNodeAnnouncer> node_;
};

}  // namespace graspga::dds
