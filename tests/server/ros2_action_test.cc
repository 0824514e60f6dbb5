// graspga-server over ROS 2's action protocol, as rmw_fastrtps maps it to DDS, with a client
// written from ROS 2's wire facts (ros2_action_client.h): goals, feedback, status, results and
// cancels, the node announcement on ros_discovery_info, and goals from both protocols in one
// queue and one status array.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <thread>

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/search.h"
#include "graspga_client.h"
#include "rmw_dds_commonPubSubTypes.h"
#include "ros2_action_client.h"
#include "server_process.h"
#include "test_goals.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using testing::goal_for;
using testing::object;
using testing::Ros2ActionClient;
using testing::small_search;
namespace ros_wire = testing::ros_wire;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr std::int8_t kAccepted = 1, kExecuting = 2, kSucceeded = 4, kCanceled = 5;
constexpr std::int8_t kErrorNone = 0, kErrorUnknownGoal = 2, kErrorGoalTerminated = 3;

ros_wire::Uuid random_uuid(std::uint8_t salt) {
  static Random rng(20261215);
  ros_wire::Uuid id{};
  for (auto& byte : id) byte = static_cast<std::uint8_t>(rng.next() & 0xff);
  id[0] = salt;
  return id;
}

ros_wire::SendGoalRequest ros_goal(const ros_wire::Uuid& id, const client::Goal& goal) {
  ros_wire::SendGoalRequest request;
  request.goal_id().uuid(id);
  request.goal(goal);
  return request;
}

/// A goal that runs until it is canceled (feedback every 1000 generations).
client::Goal endless_goal() {
  PlanParameters search = small_search(3, 40, 1000000);
  search.feedback_every = 1000;
  return goal_for(object("torus", 300, 3), search);
}

ros_wire::CancelRequest cancel_request(const ros_wire::Uuid& goal, std::int32_t sec = 0,
                                       std::uint32_t nanosec = 0) {
  ros_wire::CancelRequest request;
  request.goal_info().goal_id().uuid(goal);
  request.goal_info().stamp().sec(sec);
  request.goal_info().stamp().nanosec(nanosec);
  return request;
}

std::vector<ros_wire::Uuid> canceling(const ros_wire::CancelResponse& response) {
  std::vector<ros_wire::Uuid> ids;
  for (const auto& info : response.goals_canceling()) ids.push_back(info.goal_id().uuid());
  return ids;
}

TEST(Ros2ActionTest, TheTypeNamesAreRos2s) {
  using namespace graspga_interfaces::action::dds_;
  EXPECT_EQ(PlanGrasps_SendGoal_Request_PubSubType().getName(),
            std::string("graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_"));
  EXPECT_EQ(PlanGrasps_SendGoal_Response_PubSubType().getName(),
            std::string("graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Response_"));
  EXPECT_EQ(PlanGrasps_GetResult_Response_PubSubType().getName(),
            std::string("graspga_interfaces::action::dds_::PlanGrasps_GetResult_Response_"));
  EXPECT_EQ(PlanGrasps_FeedbackMessage_PubSubType().getName(),
            std::string("graspga_interfaces::action::dds_::PlanGrasps_FeedbackMessage_"));
  EXPECT_EQ(action_msgs::srv::dds_::CancelGoal_Request_PubSubType().getName(),
            std::string("action_msgs::srv::dds_::CancelGoal_Request_"));
}

TEST(Ros2ActionTest, ARos2ClientGetsTheGraspsOfOfflineWithFeedbackAndStatus) {
  const int domain = 182;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Ros2ActionClient ros(domain);
  ASSERT_TRUE(ros.wait_for_action_server(15s)) << server.log();

  const LoadedObject duck = object("duck", 1200, 7);
  const PlanParameters search = small_search(7, 40, 12);
  const ros_wire::Uuid id = random_uuid(1);
  const auto accepted = ros.send_goal(ros_goal(id, goal_for(duck, search)), 10s);
  ASSERT_TRUE(accepted.has_value()) << server.log();
  EXPECT_TRUE(accepted->accepted());
  EXPECT_GT(accepted->stamp().sec(), 0);

  const auto result = ros.get_result(id, 60s);  // answered when the goal ends
  ASSERT_TRUE(result.has_value()) << server.log();
  EXPECT_EQ(result->status(), kSucceeded) << result->result().message();

  // The same search offline, in this process: the same grasps, bit for bit.
  const auto [offline, expected] = testing::plan_offline(duck, search);
  const auto& got = result->result();
  ASSERT_EQ(got.grasps().size(), expected.size());
  ASSERT_GT(expected.size(), 0u);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const GraspRecord record = dds::from_wire_grasp(got.grasps()[i]);
    EXPECT_EQ(record.indices, expected[i].indices);
    EXPECT_EQ(record.epsilon, expected[i].epsilon);
    EXPECT_EQ(record.contacts, expected[i].contacts);
  }
  EXPECT_EQ(got.evaluations(), offline.evaluations);
  EXPECT_EQ(got.unique_force_closure(), offline.archive.size());

  // Feedback of every generation and the status through to succeeded, on ROS 2's topics.
  ASSERT_TRUE(ros.wait_status(id, kSucceeded, 5s));
  const auto feedback = ros.feedback(id);
  ASSERT_EQ(feedback.size(), 13u);
  for (std::size_t g = 0; g < feedback.size(); ++g)
    EXPECT_EQ(feedback[g].feedback().generation(), static_cast<int>(g));
  EXPECT_EQ(feedback.back().feedback().best_epsilon(), expected.front().epsilon);
  const auto statuses = ros.statuses(id);
  EXPECT_EQ(statuses.back(), kSucceeded);
  EXPECT_TRUE(std::find(statuses.begin(), statuses.end(), kExecuting) != statuses.end());

  // Asked again, the stored result; an unknown goal is STATUS_UNKNOWN with an empty result.
  const auto again = ros.get_result(id, 5s);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->result().grasps().size(), expected.size());
  const auto unknown = ros.get_result(random_uuid(2), 5s);
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->status(), 0);
  EXPECT_TRUE(unknown->result().grasps().empty());
  EXPECT_EQ(ros.foreign_replies(), 0);
  EXPECT_THAT(server.log(), HasSubstr("accepted: duck, 1200 points, ga 40 x 12"));
}

/// The goal of docs/ros2.md's `ros2 action send_goal` line, field by field as ROS 2 fills it
/// from that YAML (what it leaves out is zero or empty).
TEST(Ros2ActionTest, TheDocumentedGoalSucceeds) {
  const int domain = 181;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Ros2ActionClient ros(domain);
  ASSERT_TRUE(ros.wait_for_action_server(15s)) << server.log();
  client::Goal goal;
  goal.target().name("cube6");
  goal.target().positions({1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1});
  goal.target().normals({-1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1});
  goal.contact_model().friction_half_angle_deg(10.0);
  goal.contact_model().cone_edges(8);
  goal.search().seed(1);
  goal.search().population(20);
  goal.search().generations(5);
  goal.search().crossover_probability(0.9);
  goal.search().mutation_probability(0.48);
  goal.search().top_k(3);
  goal.search().feedback_every(1);
  goal.hand().fingers(4);  // numbers are taken as sent: a ROS 2 goal names its fingers
  goal.frame().frame_id("cube6");
  goal.frame().unit("m");
  const ros_wire::Uuid id = random_uuid(4);
  const auto accepted = ros.send_goal(ros_goal(id, goal), 10s);
  ASSERT_TRUE(accepted.has_value() && accepted->accepted()) << server.log();
  const auto result = ros.get_result(id, 30s);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status(), kSucceeded) << result->result().message();
  ASSERT_EQ(result->result().grasps().size(), 3u);
  for (const auto& grasp : result->result().grasps()) {
    EXPECT_NEAR(grasp.epsilon(), 0.1078613, 5e-8);
    EXPECT_EQ(grasp.indices().size(), 4u);
    const auto& q = grasp.pose().orientation();
    EXPECT_NEAR(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w(), 1.0, 1e-12);
  }
  EXPECT_EQ(result->result().frame_id(), "cube6");
  EXPECT_EQ(result->result().unit(), "m");
  ASSERT_TRUE(ros.wait_status(id, kSucceeded, 5s));
  EXPECT_EQ(ros.feedback(id).size(), 6u);  // generations 0 to 5
}

TEST(Ros2ActionTest, ARejectedGoalIsAcceptedFalse) {
  const int domain = 183;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Ros2ActionClient ros(domain);
  ASSERT_TRUE(ros.wait_for_action_server(15s)) << server.log();
  client::Goal goal = goal_for(object("torus", 300, 3), small_search(3));
  goal.search().population(1);
  const auto reply = ros.send_goal(ros_goal(random_uuid(3), goal), 10s);
  ASSERT_TRUE(reply.has_value()) << server.log();
  EXPECT_FALSE(reply->accepted());
  EXPECT_TRUE(server.wait_log("rejected: population", 5s)) << server.log();
}

TEST(Ros2ActionTest, CancelGoalCancelsWhatRos2SaysInOneQueueWithGraspgaClients) {
  const int domain = 184;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Ros2ActionClient ros(domain);
  client::Client graspga(domain);
  ASSERT_TRUE(ros.wait_for_action_server(15s)) << server.log();
  ASSERT_TRUE(graspga.wait_for_server(15s)) << server.log();

  // One worker: the first goal runs, the others wait in the one queue.
  const ros_wire::Uuid running = random_uuid(10), queued = random_uuid(11);
  const auto first = ros.send_goal(ros_goal(running, endless_goal()), 10s);
  ASSERT_TRUE(first.has_value() && first->accepted()) << server.log();
  ASSERT_TRUE(ros.wait_status(running, kExecuting, 10s)) << server.log();
  std::this_thread::sleep_for(10ms);  // a later acceptance stamp for the next goals
  const auto second = ros.send_goal(ros_goal(queued, endless_goal()), 10s);
  ASSERT_TRUE(second.has_value() && second->accepted());
  const auto from_graspga = graspga.submit(endless_goal());
  ASSERT_EQ(from_graspga->wait_accepted(10s), client::Acceptance::kAccepted);
  const ros_wire::Uuid keyed = from_graspga->id();
  // The ROS 2 client sees the graspga client's goal in the one status array.
  ASSERT_TRUE(ros.wait_status(keyed, kAccepted, 10s)) << server.log();

  // One goal by id.
  auto reply = ros.cancel_goal(cancel_request(queued), 10s);
  ASSERT_TRUE(reply.has_value()) << server.log();
  EXPECT_EQ(reply->return_code(), kErrorNone);
  EXPECT_THAT(canceling(*reply), ElementsAre(queued));
  auto result = ros.get_result(queued, 10s);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status(), kCanceled);
  reply = ros.cancel_goal(cancel_request(queued), 10s);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->return_code(), kErrorGoalTerminated);
  EXPECT_TRUE(canceling(*reply).empty());
  reply = ros.cancel_goal(cancel_request(random_uuid(12)), 10s);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->return_code(), kErrorUnknownGoal);

  // A zero id with a stamp: the goals accepted at or before it, here only the running one.
  reply = ros.cancel_goal(
      cancel_request(ros_wire::Uuid{}, first->stamp().sec(), first->stamp().nanosec()), 10s);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->return_code(), kErrorNone);
  EXPECT_THAT(canceling(*reply), ElementsAre(running));
  result = ros.get_result(running, 20s);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status(), kCanceled);
  EXPECT_THAT(result->result().message(), HasSubstr("canceled on request"));

  // A zero id and a zero stamp: every goal, the graspga client's as well.
  reply = ros.cancel_goal(cancel_request(ros_wire::Uuid{}), 10s);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->return_code(), kErrorNone);
  EXPECT_THAT(canceling(*reply), ElementsAre(keyed));
  const auto keyed_result = from_graspga->wait_result(20s);
  ASSERT_TRUE(keyed_result.has_value()) << server.log();
  EXPECT_EQ(keyed_result->status(), kCanceled);
  // Nothing left: rcl answers ERROR_NONE with no goals.
  reply = ros.cancel_goal(cancel_request(ros_wire::Uuid{}), 10s);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->return_code(), kErrorNone);
  EXPECT_TRUE(canceling(*reply).empty());
  EXPECT_EQ(ros.foreign_replies(), 0);
}

TEST(Ros2ActionTest, WithTwoServersEachRos2GoalIsAnsweredAndRunOnce) {
  const int domain = 193;
  testing::ServerProcess first(domain, {"--workers", "1"});
  testing::ServerProcess second(domain, {"--workers", "1"});
  client::Client graspga(domain);
  ASSERT_TRUE(graspga.wait_for_server(15s));
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (graspga.servers().size() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  ASSERT_EQ(graspga.servers().size(), 2u);
  std::this_thread::sleep_for(1500ms);  // past each server's settling time (--unnamed-settle)
  Ros2ActionClient ros(domain);
  ASSERT_TRUE(ros.wait_for_action_server(15s, 2));  // docs/ros2.md, "Several servers"
  const LoadedObject torus = object("torus", 300, 5);
  std::vector<ros_wire::Uuid> ids;
  for (std::uint8_t k = 0; k < 4; ++k) {
    ids.push_back(random_uuid(static_cast<std::uint8_t>(30 + k)));
    const auto reply = ros.send_goal(ros_goal(ids.back(), goal_for(torus, small_search(k))), 10s);
    ASSERT_TRUE(reply.has_value() && reply->accepted());
  }
  for (const auto& id : ids) {
    const auto result = ros.get_result(id, 30s);
    ASSERT_TRUE(result.has_value());
    EXPECT_EQ(result->status(), kSucceeded);
  }
  std::this_thread::sleep_for(300ms);  // a second server's late reply would have come by now
  EXPECT_EQ(ros.send_goal_replies(), 4);
  int accepted = 0, succeeded = 0;
  for (const std::string& log : {first.log(), second.log()}) {
    for (std::size_t at = log.find(" accepted: "); at != std::string::npos;
         at = log.find(" accepted: ", at + 1))
      ++accepted;
    for (std::size_t at = log.find(" succeeded"); at != std::string::npos;
         at = log.find(" succeeded", at + 1))
      ++succeeded;
  }
  EXPECT_EQ(accepted, 4) << first.log() << second.log();
  EXPECT_EQ(succeeded, 4);
}

/// Reads ros_discovery_info in the given layout, keeping the last sample of each participant.
template <typename PubSubType, typename Info>
class DiscoveryInfoReader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit DiscoveryInfoReader(eprosima::fastdds::dds::DomainParticipant* participant,
                               const std::string& type_name) {
    namespace fdds = eprosima::fastdds::dds;
    auto* pub_sub = new PubSubType();
    pub_sub->setName(type_name.c_str());
    fdds::TypeSupport type(pub_sub);
    type.register_type(participant);
    auto* topic =
        participant->create_topic("ros_discovery_info", type_name, fdds::TOPIC_QOS_DEFAULT);
    fdds::DataReaderQos qos;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    subscriber_ = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    subscriber_->create_datareader(topic, qos, this);
  }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Info info;
    eprosima::fastdds::dds::SampleInfo sample;
    while (reader->take_next_sample(&info, &sample) == ReturnCode_t::RETCODE_OK) {
      if (!sample.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      infos_.push_back(info);
    }
  }
  std::vector<Info> infos() {
    std::lock_guard<std::mutex> lock(mutex_);
    return infos_;
  }
  /// Waits for an announcement of a node named `name`.
  std::optional<Info> wait_node(const std::string& name, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      for (const auto& info : infos())
        for (const auto& node : info.node_entities_info_seq())
          if (node.node_name() == name) return info;
      std::this_thread::sleep_for(20ms);
    }
    return std::nullopt;
  }

 private:
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::vector<Info> infos_;
};

template <typename Gid>
eprosima::fastrtps::rtps::GUID_t guid_of_gid(const Gid& gid) {
  eprosima::fastrtps::rtps::GUID_t guid;
  std::copy(gid.data().begin(), gid.data().begin() + 12, guid.guidPrefix.value);
  std::copy(gid.data().begin() + 12, gid.data().begin() + 16, guid.entityId.value);
  return guid;
}

TEST(Ros2ActionTest, TheServerIsARos2NodeOnRosDiscoveryInfo) {
  const int domain = 185;
  testing::ServerProcess server(domain, {"--ros-node", "/planning/grasps"});
  Ros2ActionClient ros(domain);
  using Jazzy = rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_;
  DiscoveryInfoReader<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType, Jazzy> graph(
      ros.participant(), "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  ASSERT_TRUE(ros.wait_for_action_server(15s)) << server.log();
  const auto info = graph.wait_node("grasps", 10s);
  ASSERT_TRUE(info.has_value()) << server.log();
  const auto& node = info->node_entities_info_seq().front();
  EXPECT_EQ(node.node_namespace(), "/planning");
  // The node's writers include the send_goal service's reply writer, and its participant gid
  // is that writer's participant (entity id 0.0.1.c1).
  const auto send_goal = ros.send_goal(ros_goal(random_uuid(20), endless_goal()), 10s);
  ASSERT_TRUE(send_goal.has_value());
  const auto replier = ros.send_goal_replier();
  bool listed = false;
  std::ostringstream writers;
  for (const auto& gid : node.writer_gid_seq()) {
    listed |= guid_of_gid(gid) == replier;
    writers << guid_of_gid(gid) << " ";
  }
  EXPECT_TRUE(listed) << "replier " << replier << " not among the node's writers " << writers.str();
  EXPECT_EQ(node.reader_gid_seq().size(), 3u);  // the three services' request readers
  const auto participant = guid_of_gid(info->gid());
  EXPECT_EQ(participant.guidPrefix, replier.guidPrefix);
  EXPECT_EQ(participant.entityId, eprosima::fastrtps::rtps::c_EntityId_RTPSParticipant);
  ros.cancel_goal(cancel_request(ros_wire::Uuid{}), 10s);
}

TEST(Ros2ActionTest, HumblesGraphLayoutHas24ByteGids) {
  const int domain = 186;
  testing::ServerProcess server(domain, {"--ros-distro", "humble"});
  Ros2ActionClient ros(domain);
  using Humble = rmw_dds_common_humble::msg::dds_::ParticipantEntitiesInfo_;
  DiscoveryInfoReader<rmw_dds_common_humble::msg::dds_::ParticipantEntitiesInfo_PubSubType, Humble>
      graph(ros.participant(), "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  ASSERT_TRUE(ros.wait_for_action_server(15s)) << server.log();
  const auto info = graph.wait_node("graspga_server", 10s);
  ASSERT_TRUE(info.has_value()) << server.log();
  EXPECT_EQ(info->node_entities_info_seq().front().node_namespace(), "/");
  const auto& gid = info->gid().data();
  EXPECT_TRUE(std::all_of(gid.begin() + 16, gid.end(), [](auto byte) { return byte == 0; }));
}

TEST(Ros2ActionTest, WithNoRosTheServicesAreNotServed) {
  const int domain = 187;
  testing::ServerProcess server(domain, {"--no-ros"});
  client::Client graspga(domain);
  ASSERT_TRUE(graspga.wait_for_server(15s)) << server.log();
  Ros2ActionClient ros(domain);
  EXPECT_FALSE(ros.wait_for_action_server(2s));
}

}  // namespace
}  // namespace graspga
