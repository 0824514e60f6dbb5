// DDS-Security end to end (docs/security.md): a real graspga-server process with the test PKI's
// server identity, and client, monitor and uncredentialed participants in this process or as
// graspga-request processes. The PKI is made at test time by make-test-pki.sh.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "graspgaPubSubTypes.h"
#include "observer.h"
#include "protocol/fleet.h"
#include "protocol/participant.h"
#include "protocol/status.h"
#include "protocol/take_listener.h"
#include "protocol/uuid.h"
#include "server_process.h"
#include "test_goals.h"
#include "tests/common/run_command.h"
#include "tests/common/test_pki.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using client::Acceptance;
using client::Client;
using testing::goal_for;
using ::testing::HasSubstr;
using testing::object;
using testing::security_dir;
using testing::small_search;
using ::testing::ThrowsMessage;
namespace wire = ::graspga_interfaces::msg::dds_;
namespace wire_action = ::graspga_interfaces::action::dds_;

const std::string kAction = dds::kDefaultActionName;

std::vector<std::string> secured_server_args(std::vector<std::string> more = {}) {
  std::vector<std::string> args{"--security", security_dir("server")};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// Remembers the participant of every remote writer and reader of a graspga topic
/// ("rt/graspga/...") a participant discovers.
class TopicDiscovery final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using Prefix = eprosima::fastrtps::rtps::GuidPrefix_t;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    count(info.info.topicName().to_string(), info.info.guid().guidPrefix);
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    count(info.info.topicName().to_string(), info.info.guid().guidPrefix);
  }
  /// The graspga endpoints discovered, but for those of the participant `except`.
  int graspga_endpoints(const std::optional<dds::Uuid>& except = std::nullopt) const {
    std::lock_guard<std::mutex> lock(mutex_);
    int count = 0;
    for (const Prefix& prefix : owners_) {
      std::array<std::uint8_t, 12> bytes{};
      std::copy(std::begin(prefix.value), std::end(prefix.value), bytes.begin());
      count += !except || dds::participant_id(bytes) != *except;
    }
    return count;
  }

 private:
  void count(const std::string& topic, const Prefix& owner) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (topic.rfind("rt/graspga/", 0) == 0) owners_.push_back(owner);
  }
  mutable std::mutex mutex_;
  std::vector<Prefix> owners_;
};

/// Waits until `predicate` holds or the timeout passes; true if it held.
template <typename Predicate>
bool eventually(Predicate predicate, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

/// A goal that runs until canceled (or for minutes).
client::Goal endless_goal() {
  PlanParameters parameters = testing::small_search(3, 20, 1000000);
  return testing::goal_for(testing::object("torus", 300, 3), parameters);
}

TEST(SecurityTest, AParticipantWithoutCredentialsDiscoversNoTopicAndIsNotAnswered) {
  testing::ServerProcess server(151, secured_server_args());
  Client secured(151, kAction, "", security_dir("client"));
  ASSERT_TRUE(secured.wait_for_server(15s)) << server.log();  // the server is there

  TopicDiscovery with_credentials;
  dds::Participant control(151, "graspga_test_control",
                           dds::ParticipantOptions{"", security_dir("client")}, &with_credentials);
  ASSERT_TRUE(eventually([&] { return with_credentials.graspga_endpoints() > 0; }, 15s));

  TopicDiscovery without_credentials;
  dds::Participant plain(151, "graspga_test_plain", {}, &without_credentials);
  Client plain_client(151);
  EXPECT_FALSE(plain_client.wait_for_server(3s));
  const auto handle = plain_client.submit(endless_goal());
  EXPECT_EQ(handle->wait_accepted(2s), Acceptance::kPending);
  // It sees the endpoints of the uncredentialed client beside it, and none other.
  EXPECT_GT(without_credentials.graspga_endpoints(), 0);
  EXPECT_EQ(without_credentials.graspga_endpoints(plain_client.client_id()), 0);
  EXPECT_THAT(server.log(), ::testing::Not(HasSubstr(dds::to_string(handle->id()))));
}

TEST(SecurityTest, AMonitorSeesStatusAndFeedbackButCanNeitherSubmitNorCancel) {
  testing::ServerProcess server(152, secured_server_args());
  client::Observer monitor(152, kAction, "", security_dir("monitor"));
  const dds::ActionTopics topics = dds::action_topics(kAction);
  EXPECT_THAT(monitor.readable_topics(),
              ::testing::ElementsAre(topics.servers, topics.status, topics.feedback));

  const std::string permissions = security_dir("monitor") + "/permissions.p7s";
  EXPECT_THAT([] { Client(152, kAction, "", security_dir("monitor")); },
              ThrowsMessage<dds::SecurityError>(
                  HasSubstr("cannot create a DDS writer on rt/graspga/plan_grasps/goal (default "
                            "partition): the permissions in '" +
                            permissions + "' do not allow this identity to publish it")));
  dds::Participant raw_monitor(152, "graspga_test_monitor",
                               dds::ParticipantOptions{"", security_dir("monitor")});
  EXPECT_THROW(raw_monitor.writer(raw_monitor.topic<wire::CancelRequest_PubSubType>(topics.cancel),
                                  dds::writer_qos(dds::TopicKind::kRequest)),
               dds::SecurityError);

  Client client(152, kAction, "", security_dir("client"));
  ASSERT_TRUE(client.wait_for_server(15s)) << server.log();
  const auto handle = client.submit(endless_goal());
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted) << handle->rejection_reason();

  bool saw_status = false;
  int feedback = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline && !(saw_status && feedback > 0)) {
    const auto event = monitor.next(200ms);
    if (!event) continue;
    if (const auto* status = std::get_if<client::ObservedEvent::Status>(&event->message)) {
      for (const auto& s : status->status_list())
        saw_status |= s.goal_info().goal_id().uuid() == handle->id();
    } else if (const auto* f =
                   std::get_if<client::ObservedEvent::FeedbackMessage>(&event->message)) {
      feedback += f->goal_id().uuid() == handle->id();
    } else if (!std::holds_alternative<client::ObservedEvent::ServerChange>(event->message)) {
      ADD_FAILURE() << "the monitor read a topic its permissions deny";
    }
  }
  EXPECT_TRUE(saw_status);
  EXPECT_GT(feedback, 0);
  EXPECT_EQ(handle->cancel(10s).return_code, dds::kCancelErrorNone);
  EXPECT_TRUE(handle->wait_result(30s));
}

TEST(SecurityTest, AClientCancelsOnlyTheGoalsItsOwnParticipantSent) {
  testing::ServerProcess server(153, secured_server_args({"--workers", "1"}));
  Client owner(153, kAction, "", security_dir("client"));
  ASSERT_TRUE(owner.wait_for_server(15s)) << server.log();
  const auto handle = owner.submit(endless_goal());
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted) << handle->rejection_reason();
  ASSERT_TRUE(handle->next_feedback(10s));  // running

  // Another participant with the same client identity: a zero cancel request ("every goal of
  // every client") and a cancel naming the owner's goal reach none of the owner's goals.
  const dds::ActionTopics topics = dds::action_topics(kAction);
  dds::Participant other(153, "graspga_test_other",
                         dds::ParticipantOptions{"", security_dir("client")});
  std::mutex mutex;
  std::condition_variable arrived;
  std::map<dds::Uuid, wire::CancelReply_> replies;
  dds::TakeListener<wire::CancelReply_> reply_listener([&](wire::CancelReply_&& reply) {
    std::lock_guard<std::mutex> lock(mutex);
    replies[reply.request_id().uuid()] = reply;
    arrived.notify_all();
  });
  other.reader(other.topic<wire::CancelReply_PubSubType>(topics.cancel_reply),
               dds::reader_qos(dds::TopicKind::kEvent), &reply_listener);
  auto* cancel_writer = other.writer(other.topic<wire::CancelRequest_PubSubType>(topics.cancel),
                                     dds::writer_qos(dds::TopicKind::kRequest));
  ASSERT_TRUE(eventually(
      [&] {
        eprosima::fastdds::dds::PublicationMatchedStatus matched;
        cancel_writer->get_publication_matched_status(matched);
        return matched.current_count > 0;
      },
      15s));
  auto ask = [&](const dds::Uuid& goal_id) {
    wire::CancelRequest_ request;
    const dds::Uuid request_id = dds::make_uuid();
    request.request_id().uuid(request_id);
    request.goal_id().uuid(goal_id);
    cancel_writer->write(&request);
    std::unique_lock<std::mutex> lock(mutex);
    EXPECT_TRUE(arrived.wait_for(lock, 10s, [&] { return replies.count(request_id) != 0; }));
    return replies[request_id];
  };
  const wire::CancelReply_ zero = ask(dds::Uuid{});
  EXPECT_EQ(zero.return_code(), dds::kCancelErrorRejected);
  EXPECT_TRUE(zero.goals_canceling().empty());
  const wire::CancelReply_ named = ask(handle->id());
  EXPECT_EQ(named.return_code(), dds::kCancelErrorUnknownGoal);
  EXPECT_TRUE(named.goals_canceling().empty());
  while (handle->next_feedback(0ms)) {
  }
  EXPECT_TRUE(handle->next_feedback(10s));  // still running
  EXPECT_EQ(handle->status(), dds::kStatusExecuting);

  // Its own participant cancels it.
  const client::CancelOutcome own = handle->cancel(10s);
  EXPECT_EQ(own.return_code, dds::kCancelErrorNone);
  EXPECT_THAT(own.goals_canceling, ::testing::ElementsAre(handle->id()));
  const auto result = handle->wait_result(30s);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status(), dds::kStatusCanceled);
}

TEST(SecurityTest, AGoalClaimingAnotherClientsIdIsRejected) {
  testing::ServerProcess server(154, secured_server_args());
  Client victim(154, kAction, "", security_dir("client"));
  ASSERT_TRUE(victim.wait_for_server(15s)) << server.log();

  const dds::ActionTopics topics = dds::action_topics(kAction);
  dds::Participant forger(154, "graspga_test_forger",
                          dds::ParticipantOptions{"", security_dir("client")});
  std::mutex mutex;
  std::condition_variable arrived;
  std::optional<wire::GoalEvent_> event;
  dds::TakeListener<wire::GoalEvent_> event_listener([&](wire::GoalEvent_&& e) {
    std::lock_guard<std::mutex> lock(mutex);
    event = e;
    arrived.notify_all();
  });
  // The server answers a goal in the partition of the client id it carries.
  forger.reader(forger.topic<wire::GoalEvent_PubSubType>(topics.goal_event),
                dds::reader_qos(dds::TopicKind::kEvent), &event_listener,
                {dds::client_partition(victim.client_id())});
  auto* goal_writer =
      forger.writer(forger.topic<wire_action::PlanGrasps_SendGoal_Request_PubSubType>(topics.goal),
                    dds::writer_qos(dds::TopicKind::kRequest));
  ASSERT_TRUE(eventually(
      [&] {
        eprosima::fastdds::dds::PublicationMatchedStatus matched;
        goal_writer->get_publication_matched_status(matched);
        return matched.current_count > 0;
      },
      15s));
  wire_action::PlanGrasps_SendGoal_Request_ request;
  request.goal_id().uuid(dds::make_uuid());
  request.goal(endless_goal());
  request.goal().client_id().uuid(victim.client_id());
  goal_writer->write(&request);
  std::unique_lock<std::mutex> lock(mutex);
  ASSERT_TRUE(arrived.wait_for(lock, 10s, [&] { return event.has_value(); })) << server.log();
  EXPECT_FALSE(event->accepted());
  EXPECT_THAT(event->reason(), HasSubstr("client id " + dds::to_string(victim.client_id()) +
                                         " is not the id of the participant that sent the goal, " +
                                         dds::to_string(dds::participant_id(forger.guid_prefix())) +
                                         " (security is on: a client sends its own)"));
}

nlohmann::json grasps_of(const std::string& json_path) {
  std::ifstream in(json_path);
  return nlohmann::json::parse(in)["grasps"];
}

// Tenants: the partitions of one identity's goal events and results are its own; another
// identity of the client role may neither make a reader of them nor receive them.
TEST(SecurityTest, AnIdentityReadsNoOtherIdentitysGoalEventsOrResults) {
  testing::ServerProcess server(155, secured_server_args());
  auto owner = std::make_unique<Client>(155, kAction, "", security_dir("client"));
  ASSERT_TRUE(owner->wait_for_server(15s)) << server.log();
  auto handle = owner->submit(goal_for(object("torus", 200, 4), small_search(4, 20, 5)));
  const auto result = handle->wait_result(30s);
  ASSERT_TRUE(result) << server.log();
  EXPECT_EQ(result->status(), dds::kStatusSucceeded);

  const dds::ActionTopics topics = dds::action_topics(kAction);
  dds::Participant other(155, "graspga_test_tenant",
                         dds::ParticipantOptions{"", security_dir("client2")});
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> ignore(
      [](wire_action::PlanGrasps_ResultMessage_&&) {});
  auto result_reader = [&](const std::vector<std::string>& partitions) {
    other.reader(other.topic<wire_action::PlanGrasps_ResultMessage_PubSubType>(topics.result),
                 dds::reader_qos(dds::TopicKind::kResult), &ignore, partitions);
  };
  // Every client's partitions, or the owner's own: refused.
  EXPECT_THAT([&] { result_reader({dds::kEveryClientPartition}); },
              ThrowsMessage<dds::SecurityError>(HasSubstr("do not allow this identity")));
  EXPECT_THAT([&] { result_reader({dds::client_partition(owner->client_id())}); },
              ThrowsMessage<dds::SecurityError>(HasSubstr("do not allow this identity")));
  // Its own identity's partitions, and the default one (Fast DDS lets a reader have it): nothing
  // of the owner's arrives there, also once the owner has left and its results moved.
  std::atomic<int> received{0};
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> count(
      [&](wire_action::PlanGrasps_ResultMessage_&&) { ++received; });
  std::vector<std::string> readable =
      dds::readable_client_partitions(true, dds::participant_id(other.guid_prefix()));
  readable.push_back("");
  other.reader(other.topic<wire_action::PlanGrasps_ResultMessage_PubSubType>(topics.result),
               dds::reader_qos(dds::TopicKind::kResult), &count, readable);
  const dds::Uuid goal_id = handle->id();
  const dds::Uuid owner_id = owner->client_id();
  handle.reset();
  owner.reset();  // it leaves: its results move to its identity's shared writers
  ASSERT_TRUE(eventually(
      [&] {
        return server.log().find("client " + dds::to_string(owner_id) + " is gone") !=
               std::string::npos;
      },
      15s))
      << server.log();
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(received.load(), 0);

  // Another participant of the owner's identity follows the owner's goal to its result.
  Client same_identity(155, kAction, "", security_dir("client"));
  ASSERT_TRUE(same_identity.wait_for_server(15s));
  EXPECT_TRUE(same_identity.attach(goal_id)->wait_result(15s).has_value());
}

TEST(SecurityTest, ASecuredRequestPlansTheSameGraspsAsAnUnsecuredOne) {
  const std::string request = std::string(GRASPGA_REQUEST_BIN) +
                              " --object duck --points 600 --population 30 --generations 10 "
                              "--seed 11 -q --json ";
  const std::string secured_json = ::testing::TempDir() + "/secured_run.json";
  const std::string plain_json = ::testing::TempDir() + "/plain_run.json";
  {
    testing::ServerProcess server(155, secured_server_args());
    const auto o = testing::run_command(request + secured_json + " --domain 155 --security " +
                                        security_dir("client"));
    ASSERT_EQ(o.exit_code, 0) << o.output << server.log();
  }
  {
    testing::ServerProcess server(155);
    const auto o = testing::run_command(request + plain_json + " --domain 155");
    ASSERT_EQ(o.exit_code, 0) << o.output << server.log();
  }
  const auto secured = grasps_of(secured_json);
  EXPECT_FALSE(secured.empty());
  EXPECT_EQ(secured, grasps_of(plain_json));
}

TEST(SecurityTest, BadSecurityDirectoriesAreClearErrorsOfTheCommands) {
  auto o = testing::run_command(std::string(GRASPGA_SERVER_BIN) +
                                " --domain 150 --security /nonexistent/server");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("graspga-server: security directory '/nonexistent/server' does "
                                  "not exist"));
  o = testing::run_command(std::string(GRASPGA_REQUEST_BIN) +
                           " --domain 150 --object torus --points 100 --security " +
                           security_dir("monitor"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("graspga-request: cannot create a DDS writer on "
                                  "rt/graspga/plan_grasps/goal (default partition): the "
                                  "permissions in '" +
                                  security_dir("monitor") +
                                  "/permissions.p7s' do not allow this identity to publish it"));
  // A server with a client's identity may not write what a server writes.
  o = testing::run_command(std::string(GRASPGA_SERVER_BIN) + " --domain 150 --security " +
                           security_dir("client"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("graspga-server: cannot create a DDS writer on "
                                  "rt/graspga/plan_grasps/goal_event (default partition)"));
}

}  // namespace
}  // namespace graspga
