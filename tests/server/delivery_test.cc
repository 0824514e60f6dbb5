// The server's side of delivery (docs/dds-contract.md, "Delivery") against a real
// graspga-server process, from a raw DDS participant that writes goal samples as it likes: the
// same goal sent again is answered and run once, another goal under a used id is refused, and a
// goal confirmed at a new epoch keeps its run and ends at that epoch.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <regex>
#include <thread>
#include <vector>

#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "protocol/take_listener.h"
#include "protocol/uuid.h"
#include "server_process.h"
#include "test_goals.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
namespace wire = ::graspga_interfaces::msg::dds_;
namespace wire_action = ::graspga_interfaces::action::dds_;
using testing::goal_for;
using testing::object;
using testing::small_search;

/// A participant that writes goals and reads every goal event and result in the default
/// partition (its goals carry a zero client id).
class RawClient {
 public:
  explicit RawClient(int domain)
      : topics_(dds::action_topics(dds::kDefaultActionName)), participant_(domain, "raw_client") {
    events_listener_ = std::make_unique<dds::TakeListener<wire::GoalEvent_>>(
        [this](wire::GoalEvent_&& e) { keep(events_, std::move(e)); });
    results_listener_ = std::make_unique<dds::TakeListener<wire_action::PlanGrasps_ResultMessage_>>(
        [this](wire_action::PlanGrasps_ResultMessage_&& r) { keep(results_, std::move(r)); });
    participant_.reader(participant_.topic<wire::GoalEvent_PubSubType>(topics_.goal_event),
                        dds::reader_qos(dds::TopicKind::kEvent), events_listener_.get());
    participant_.reader(
        participant_.topic<wire_action::PlanGrasps_ResultMessage_PubSubType>(topics_.result),
        dds::reader_qos(dds::TopicKind::kResult), results_listener_.get());
    writer_ = participant_.writer(
        participant_.topic<wire_action::PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
        dds::writer_qos(dds::TopicKind::kRequest));
  }

  bool wait_matched(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      eprosima::fastdds::dds::PublicationMatchedStatus status;
      writer_->get_publication_matched_status(status);
      if (status.current_count > 0) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  void send(wire_action::PlanGrasps_SendGoal_Request_ request) { writer_->write(&request); }

  template <typename Predicate>
  bool wait(Predicate predicate, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return predicate(events_, results_); });
  }

  std::vector<wire::GoalEvent_> events() {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_;
  }
  std::vector<wire_action::PlanGrasps_ResultMessage_> results() {
    std::lock_guard<std::mutex> lock(mutex_);
    return results_;
  }

 private:
  template <typename T>
  void keep(std::vector<T>& into, T&& sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      into.push_back(std::move(sample));
    }
    changed_.notify_all();
  }

  dds::ActionTopics topics_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<wire::GoalEvent_> events_;
  std::vector<wire_action::PlanGrasps_ResultMessage_> results_;
  std::unique_ptr<dds::TakeListener<wire::GoalEvent_>> events_listener_;
  std::unique_ptr<dds::TakeListener<wire_action::PlanGrasps_ResultMessage_>> results_listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// The server's id, from its log.
dds::Uuid server_id(const testing::ServerProcess& server) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  std::smatch found;
  const std::regex pattern("as server ([0-9a-f-]{36})");
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string log = server.log();
    if (std::regex_search(log, found, pattern)) return dds::parse_uuid(found[1]);
    std::this_thread::sleep_for(20ms);
  }
  throw std::runtime_error("the server did not say its id:\n" + server.log());
}

wire_action::PlanGrasps_SendGoal_Request_ request(const dds::Uuid& goal, const dds::Uuid& server,
                                                  std::uint32_t epoch, int generations,
                                                  std::uint64_t seed = 11) {
  wire_action::PlanGrasps_SendGoal_Request_ r;
  r.goal_id().uuid(goal);
  r.goal(goal_for(object("torus", 200, seed), small_search(seed, 20, generations)));
  r.goal().server_id().uuid(server);
  r.goal().epoch(epoch);
  return r;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(DeliveryTest, TheSameGoalSentAgainIsAnsweredAgainAndRunOnce) {
  testing::ServerProcess server(123, {"--workers", "1"});
  RawClient client(123);
  const dds::Uuid id = server_id(server);
  ASSERT_TRUE(client.wait_matched(10s)) << server.log();
  const dds::Uuid goal = dds::make_uuid();
  client.send(request(goal, id, 0, 2000));
  ASSERT_TRUE(client.wait([](auto& events, auto&) { return !events.empty(); }, 10s));
  client.send(request(goal, id, 0, 2000));  // as a client that heard nothing would
  ASSERT_TRUE(client.wait([](auto&, auto& results) { return !results.empty(); }, 30s));
  std::this_thread::sleep_for(500ms);
  for (const auto& event : client.events()) EXPECT_TRUE(event.accepted()) << event.reason();
  EXPECT_EQ(client.results().size(), 1u);
  EXPECT_EQ(count(server.log(), "goal " + dds::to_string(goal) + " executing"), 1);
  EXPECT_EQ(count(server.log(), "rejected"), 0) << server.log();
}

TEST(DeliveryTest, AnotherGoalUnderAUsedIdIsRefusedAndTheFirstRunsOn) {
  testing::ServerProcess server(124, {"--workers", "1"});
  RawClient client(124);
  const dds::Uuid id = server_id(server);
  ASSERT_TRUE(client.wait_matched(10s)) << server.log();
  const dds::Uuid goal = dds::make_uuid();
  client.send(request(goal, id, 1, 200, 11));
  client.send(request(goal, id, 1, 200, 12));  // other content, same id
  ASSERT_TRUE(client.wait([](auto&, auto& results) { return !results.empty(); }, 30s));
  std::this_thread::sleep_for(300ms);
  EXPECT_THAT(
      server.log(),
      HasSubstr("goal " + dds::to_string(goal) + " rejected: goal id " + dds::to_string(goal) +
                " is already used by another goal of this client (a goal id is for one "
                "goal)"));
  ASSERT_EQ(client.results().size(), 1u);
  EXPECT_EQ(client.results()[0].status(), dds::kStatusSucceeded);
}

TEST(DeliveryTest, AGoalConfirmedAtANewEpochKeepsItsRunAndEndsAtThatEpoch) {
  testing::ServerProcess server(125, {"--workers", "1"});
  RawClient client(125);
  const dds::Uuid id = server_id(server);
  ASSERT_TRUE(client.wait_matched(10s)) << server.log();
  const dds::Uuid goal = dds::make_uuid();
  client.send(request(goal, id, 1, 200000));
  ASSERT_TRUE(client.wait([](auto& events, auto&) { return !events.empty(); }, 10s));
  client.send(request(goal, id, 2, 200000));  // its client moved it here again
  ASSERT_TRUE(client.wait(
      [](auto& events, auto&) {
        for (const auto& e : events)
          if (e.epoch() == 2) return true;
        return false;
      },
      10s))
      << server.log();
  ASSERT_TRUE(client.wait([](auto&, auto& results) { return !results.empty(); }, 60s));
  EXPECT_EQ(client.results()[0].epoch(), 2u);
  EXPECT_THAT(server.log(),
              HasSubstr("goal " + dds::to_string(goal) + " confirmed here at epoch 2"));
  EXPECT_EQ(count(server.log(), "goal " + dds::to_string(goal) + " executing"), 1);
}

}  // namespace
}  // namespace graspga
