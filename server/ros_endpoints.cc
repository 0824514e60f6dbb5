#include "server/ros_endpoints.h"

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;

RosEndpoints::RosEndpoints(Participant& participant, const std::string& action_name,
                           RosGraphLayout layout, const std::string& node_namespace,
                           const std::string& node_name,
                           const std::vector<fdds::DataWriter*>& topic_writers, Callbacks callbacks)
    : callbacks_(std::move(callbacks)),
      goal_listener_(callbacks_.send_goal),
      cancel_listener_(callbacks_.cancel_goal),
      result_listener_(callbacks_.get_result),
      send_goal_replies_(callbacks_.reply_deliverable),
      cancel_goal_replies_(callbacks_.reply_deliverable),
      get_result_replies_(callbacks_.reply_deliverable) {
  using namespace graspga_interfaces::action::dds_;
  const RosActionServices services = ros_action_services(action_name);
  auto reply_writer = [&](auto topic, RosReplyWriter& replies) {
    fdds::DataWriter* writer = participant.writer(topic, ros_service_writer_qos(), &replies);
    replies.attach(writer);
    return writer;
  };
  std::vector<eprosima::fastrtps::rtps::GUID_t> readers, writers;
  readers.push_back(guid_of(participant.reader(
      participant.topic<PlanGrasps_SendGoal_Request_PubSubType>(services.send_goal.request),
      ros_service_reader_qos(), &goal_listener_)));
  writers.push_back(guid_of(reply_writer(
      participant.topic<PlanGrasps_SendGoal_Response_PubSubType>(services.send_goal.reply),
      send_goal_replies_)));
  readers.push_back(guid_of(
      participant.reader(participant.topic<action_msgs::srv::dds_::CancelGoal_Request_PubSubType>(
                             services.cancel_goal.request),
                         ros_service_reader_qos(), &cancel_listener_)));
  writers.push_back(guid_of(
      reply_writer(participant.topic<action_msgs::srv::dds_::CancelGoal_Response_PubSubType>(
                       services.cancel_goal.reply),
                   cancel_goal_replies_)));
  readers.push_back(guid_of(participant.reader(
      participant.topic<PlanGrasps_GetResult_Request_PubSubType>(services.get_result.request),
      ros_service_reader_qos(), &result_listener_)));
  writers.push_back(guid_of(reply_writer(
      participant.topic<PlanGrasps_GetResult_Response_PubSubType>(services.get_result.reply),
      get_result_replies_)));
  for (fdds::DataWriter* writer : topic_writers) writers.push_back(guid_of(writer));
  node_ = std::make_unique<RosNodeAnnouncer>(participant, layout, node_namespace, node_name);
  node_->publish(readers, writers);
}

void RosEndpoints::reply_send_goal(const RosRequestId& to, bool accepted,
                                   const builtin_interfaces::msg::dds_::Time_& stamp) {
  graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Response_ reply;
  reply.accepted(accepted);
  reply.stamp(stamp);
  send_goal_replies_.send(reply, to);
}

void RosEndpoints::reply_cancel(const RosRequestId& to, const RosCancelResponse& reply) {
  cancel_goal_replies_.send(reply, to);
}

void RosEndpoints::reply_result(const RosRequestId& to, const RosResultResponse& reply) {
  get_result_replies_.send(reply, to);
}

int RosEndpoints::flush() {
  int dropped = 0;
  for (RosReplyWriter* replies : {&send_goal_replies_, &cancel_goal_replies_, &get_result_replies_})
    dropped += replies->flush();
  return dropped;
}

}  // namespace graspga::dds
