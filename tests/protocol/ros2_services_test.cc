#include "protocol/ros2_services.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <thread>

#include "action_msgsPubSubTypes.h"
#include "protocol/participant.h"

namespace graspga::dds {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Ros2ServicesTest, TopicNamesAreRmwFastrtpss) {
  const RosActionServices services = ros_action_services("graspga/plan_grasps");
  EXPECT_EQ(services.send_goal.request, "rq/graspga/plan_grasps/_action/send_goalRequest");
  EXPECT_EQ(services.send_goal.reply, "rr/graspga/plan_grasps/_action/send_goalReply");
  EXPECT_EQ(services.cancel_goal.request, "rq/graspga/plan_grasps/_action/cancel_goalRequest");
  EXPECT_EQ(services.get_result.reply, "rr/graspga/plan_grasps/_action/get_resultReply");
  EXPECT_THROW(ros_action_services("/bad"), std::invalid_argument);
}

TEST(Ros2ServicesTest, ServiceQosIsRos2sDefault) {
  const auto writer = ros_service_writer_qos();
  EXPECT_EQ(writer.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(writer.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(writer.history().depth, 10);
  const auto reader = ros_service_reader_qos();
  EXPECT_EQ(reader.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(reader.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(reader.history().depth, 10);
}

TEST(Ros2ServicesTest, TheRequestIdIsTheReplyReaderWhenTheRequestNamesOne) {
  fdds::SampleInfo info;
  info.sample_identity.writer_guid().guidPrefix.value[0] = 1;
  info.sample_identity.writer_guid().entityId = rtps::EntityId_t(0x103);  // a writer
  info.sample_identity.sequence_number() = rtps::SequenceNumber_t(0, 7);
  EXPECT_EQ(ros_request_id(info).guid, info.sample_identity.writer_guid());
  EXPECT_FALSE(is_reader_guid(ros_request_id(info).guid));
  info.related_sample_identity.writer_guid().guidPrefix.value[0] = 1;
  info.related_sample_identity.writer_guid().entityId = rtps::EntityId_t(0x104);  // a reader
  const RosRequestId id = ros_request_id(info);
  EXPECT_EQ(id.guid, info.related_sample_identity.writer_guid());
  EXPECT_TRUE(is_reader_guid(id.guid));
  EXPECT_EQ(id.sequence, rtps::SequenceNumber_t(0, 7));
  const auto params = reply_parameters(id);
  EXPECT_EQ(params.related_sample_identity().writer_guid(), id.guid);
  EXPECT_EQ(params.related_sample_identity().sequence_number(), id.sequence);
}

TEST(Ros2ServicesTest, GraphLayoutsByDistribution) {
  EXPECT_EQ(parse_ros_graph_layout("jazzy"), RosGraphLayout::kJazzy);
  EXPECT_EQ(parse_ros_graph_layout("rolling"), RosGraphLayout::kJazzy);
  EXPECT_EQ(parse_ros_graph_layout("humble"), RosGraphLayout::kHumble);
  EXPECT_THAT([] { parse_ros_graph_layout("foxy"); },
              ThrowsMessage<std::invalid_argument>(
                  "ROS 2 distribution 'foxy' is not one of humble, iron, jazzy, kilted, rolling"));
}

/// A reply reader in a partition the reply writer is not in, moved into the writer's later:
/// a client whose reply reader has not matched the server's reply writer yet.
class LateReplyReader : public fdds::DataReaderListener {
 public:
  explicit LateReplyReader(int domain, const std::string& topic_name) {
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(domain), fdds::PARTICIPANT_QOS_DEFAULT);
    fdds::TypeSupport type(new action_msgs::srv::dds_::CancelGoal_Response_PubSubType());
    type.register_type(participant_);
    auto* topic =
        participant_->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::SubscriberQos qos;
    qos.partition().push_back("elsewhere");
    subscriber_ = participant_->create_subscriber(qos);
    reader_ = subscriber_->create_datareader(topic, ros_service_reader_qos(), this);
  }
  ~LateReplyReader() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  rtps::GUID_t guid() const { return reader_->guid(); }
  void join_default_partition() { subscriber_->set_qos(fdds::SUBSCRIBER_QOS_DEFAULT); }
  void on_data_available(fdds::DataReader* reader) override {
    action_msgs::srv::dds_::CancelGoal_Response_ reply;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&reply, &info) == ReturnCode_t::RETCODE_OK) {
      std::lock_guard<std::mutex> lock(mutex_);
      related_.push_back(info.related_sample_identity);
      codes_.push_back(reply.return_code());
    }
    changed_.notify_all();
  }
  bool wait_reply(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [this] { return !related_.empty(); });
  }
  std::vector<rtps::SampleIdentity> related() {
    std::lock_guard<std::mutex> lock(mutex_);
    return related_;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<rtps::SampleIdentity> related_;
  std::vector<std::int8_t> codes_;
};

TEST(Ros2ServicesTest, AReplyWaitsForItsReaderToMatchThenCarriesTheRequestIdentity) {
  const int domain = 188;
  const std::string topic = "rr/test/_action/cancel_goalReply";
  Participant server(domain, "graspga_test_ros_server");
  RosReplyWriter replies;
  auto* writer =
      server.writer(server.topic<action_msgs::srv::dds_::CancelGoal_Response_PubSubType>(topic),
                    ros_service_writer_qos(), &replies);
  replies.attach(writer);
  LateReplyReader client(domain, topic);
  const RosRequestId request{client.guid(), rtps::SequenceNumber_t(0, 42)};
  action_msgs::srv::dds_::CancelGoal_Response_ reply;
  reply.return_code(2);
  replies.send(reply, request);
  EXPECT_EQ(replies.pending(), 1u);  // its reader has not matched: held, not lost
  EXPECT_EQ(replies.flush(), 0);
  EXPECT_FALSE(client.wait_reply(300ms));
  client.join_default_partition();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (replies.pending() > 0 && std::chrono::steady_clock::now() < deadline) {
    replies.flush();
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(replies.pending(), 0u);
  ASSERT_TRUE(client.wait_reply(5s));
  const auto related = client.related();
  ASSERT_EQ(related.size(), 1u);
  EXPECT_EQ(related[0].writer_guid(), request.guid);
  EXPECT_EQ(related[0].sequence_number(), request.sequence);
}

TEST(Ros2ServicesTest, AReplyWhoseReaderNeverMatchesIsDroppedAfterTheWait) {
  Participant server(189, "graspga_test_ros_server");
  RosReplyWriter replies({}, 100ms);
  auto* writer = server.writer(server.topic<action_msgs::srv::dds_::CancelGoal_Response_PubSubType>(
                                   "rr/test/_action/cancel_goalReply"),
                               ros_service_writer_qos(), &replies);
  replies.attach(writer);
  rtps::GUID_t nobody;
  nobody.guidPrefix.value[0] = 9;
  nobody.entityId = rtps::EntityId_t(0x204);  // a reader's kind
  replies.send(action_msgs::srv::dds_::CancelGoal_Response_{}, {nobody, {0, 1}});
  EXPECT_EQ(replies.flush(), 0);
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(replies.flush(), 1);
  EXPECT_EQ(replies.pending(), 0u);
}

}  // namespace
}  // namespace graspga::dds
