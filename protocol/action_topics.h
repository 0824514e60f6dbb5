#pragma once
/// @file
/// Names and QoS of the graspga action's DDS topics (docs/dds-contract.md), shared by the server
/// and every client so both sides always agree. QoS is set explicitly on every entity: Fast DDS's
/// defaults differ between writers and readers and would silently lose large samples.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

namespace graspga::dds {

/// Default action name: ROS 2 action `graspga/plan_grasps`.
inline constexpr const char* kDefaultActionName = "graspga/plan_grasps";

/// The DDS topic names of one action (ROS topic T is DDS topic rt/T).
struct ActionTopics {
  std::string goal;          ///< rt/<action>/goal: PlanGrasps_SendGoal_Request_
  std::string cancel;        ///< rt/<action>/cancel: CancelRequest_
  std::string cancel_reply;  ///< rt/<action>/cancel_reply: CancelReply_ (keyed by request id)
  std::string goal_event;    ///< rt/<action>/goal_event: GoalEvent_ (keyed by goal id)
  std::string feedback;      ///< rt/<action>/_action/feedback: PlanGrasps_FeedbackMessage_
  std::string status;        ///< rt/<action>/_action/status: action_msgs GoalStatusArray_
  std::string result;        ///< rt/<action>/result: PlanGrasps_ResultMessage_ (keyed by goal id)
  std::string servers;       ///< rt/<action>/servers: ServerState_ (keyed by server id)
  // What RViz2 and Foxglove draw (docs/ros2.md, "RViz2 and Foxglove"), in ROS 2's own types.
  std::string viz_cloud;    ///< rt/<action>/viz/cloud: sensor_msgs PointCloud2_
  std::string viz_markers;  ///< rt/<action>/viz/markers: visualization_msgs MarkerArray_
  std::string viz_poses;    ///< rt/<action>/viz/poses: geometry_msgs PoseArray_
  std::string viz_fitness;  ///< rt/<action>/viz/fitness: GenerationStats_
};

/// Topic names for an action name such as "graspga/plan_grasps".
/// @throws std::invalid_argument if the name is empty, starts or ends with '/', or has
///         characters outside [A-Za-z0-9_/] (ROS 2 name rules).
ActionTopics action_topics(const std::string& action_name);

/// The kinds of topic, each with its own QoS.
enum class TopicKind {
  kRequest,   ///< goal, cancel: reliable, volatile, keep all.
  kEvent,     ///< goal_event, cancel_reply, servers: reliable, transient local, keep last 1 per
              ///< instance.
  kFeedback,  ///< reliable, volatile, keep last 10 (ROS 2 action feedback).
  kStatus,    ///< reliable, transient local, keep last 1 (ROS 2 action status).
  kResult,    ///< reliable, transient local, keep last 1 per goal, kept until expiry.
  kViz,       ///< reliable, transient local, keep last 1: RViz2's displays (reliable, keep last
              ///< 5, volatile by default) match, and a late one set to transient local gets the
              ///< last sample; a keep-last writer never blocks the goal that writes.
};

/// Writer QoS of a topic kind; matches reader_qos() of the same kind. Reliable writers
/// heartbeat every 100 ms while readers have not acknowledged everything: a reader that missed
/// the first heartbeat (Cyclone DDS drops it before it has discovered the writer) waits at most
/// that long, not Fast DDS's default 3 s.
eprosima::fastdds::dds::DataWriterQos writer_qos(TopicKind kind);
/// Reader QoS of a topic kind.
eprosima::fastdds::dds::DataReaderQos reader_qos(TopicKind kind);

/// ROS_DOMAIN_ID if set to a valid domain (0..232), else 0. Fast DDS ignores the variable, so
/// graspga reads it itself. @throws std::invalid_argument if set but not a valid domain id.
int default_domain_id();

/// Parses a domain id (0..232). @throws std::invalid_argument naming the value.
int parse_domain_id(const std::string& text);

}  // namespace graspga::dds
