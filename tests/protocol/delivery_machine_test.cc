// One client's share of the fleet's rules (protocol/delivery_machine.h), event by event: no
// write before the server's reader matched, sends again until answered, moves at a new epoch,
// confirms after a server's stall, takes the current epoch's result once, and ends at its
// deadline.

#include "protocol/delivery_machine.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace graspga::dds {
namespace {

constexpr double kNoDeadline = std::numeric_limits<double>::infinity();

Uuid id(std::uint8_t n) {
  Uuid u{};
  u[0] = n;
  return u;
}

ServerView server(const Uuid& server_id, std::vector<GoalClaim> running = {},
                  std::uint32_t incarnation = 0) {
  ServerView view;
  view.id = server_id;
  view.workers = 1;
  view.max_queued = 4;
  view.incarnation = incarnation;
  view.running = std::move(running);
  return view;
}

std::vector<DeliveryAction> of(const std::vector<DeliveryAction>& actions,
                               DeliveryAction::Kind kind) {
  std::vector<DeliveryAction> found;
  for (const auto& action : actions)
    if (action.kind == kind) found.push_back(action);
  return found;
}

const Uuid kA = id(1);
const Uuid kB = id(2);
const Uuid kGoal = id(50);

TEST(DeliveryMachineTest, AGoalIsWrittenOnlyOnceItsServersReaderMatched) {
  DeliveryMachine client;
  EXPECT_TRUE(client.submit(kGoal, true, kNoDeadline, 0.0, 0.0).empty());  // no server known
  EXPECT_TRUE(client.on_server_state(server(kA), 0.1, 0.1).empty());       // state, no match
  const auto sent = of(client.on_matched({kA}, 0.2, 0.2), DeliveryAction::kSend);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].server, kA);
  EXPECT_EQ(sent[0].epoch, 1u);
}

TEST(DeliveryMachineTest, AGoalWithNoAnswerIsSentAgainAt1And2And4Seconds) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_matched({kA}, 0.0, 0.0);
  ASSERT_EQ(of(client.submit(kGoal, true, kNoDeadline, 0.0, 0.0), DeliveryAction::kSend).size(),
            1u);
  std::vector<double> resent;
  for (double t = 0.05; t < 7.5; t += 0.05)
    for (const auto& send : of(client.on_tick(t, t), DeliveryAction::kSend)) {
      EXPECT_EQ(send.epoch, 1u);  // the same goal, the same epoch
      resent.push_back(t);
    }
  ASSERT_EQ(resent.size(), 3u);
  EXPECT_NEAR(resent[0], 1.0, 0.11);  // within a tick of 0.05 s
  EXPECT_NEAR(resent[1], 3.0, 0.11);
  EXPECT_NEAR(resent[2], 7.0, 0.11);
  client.on_event(kGoal, kA, 1, true, 7.2);
  EXPECT_TRUE(of(client.on_tick(12.0, 12.0), DeliveryAction::kSend).empty());
}

TEST(DeliveryMachineTest, AGoalOfALostServerMovesAtTheNextEpochAndOnlyItsResultCounts) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_server_state(server(kB, {{id(99), 1}}), 0.0, 0.0);  // B is busy: A is chosen
  client.on_matched({kA, kB}, 0.0, 0.0);
  ASSERT_EQ(of(client.submit(kGoal, true, kNoDeadline, 0.0, 0.0), DeliveryAction::kSend)[0].server,
            kA);
  client.on_event(kGoal, kA, 1, true, 0.1);
  const auto moved = client.on_server_lost(kA, 4.0, 4.0);
  const auto failovers = of(moved, DeliveryAction::kFailover);
  ASSERT_EQ(failovers.size(), 1u);
  EXPECT_EQ(failovers[0].from, kA);
  EXPECT_EQ(failovers[0].server, kB);
  EXPECT_NEAR(failovers[0].lost_after_s, 4.0, 1e-9);
  const auto sent = of(moved, DeliveryAction::kSend);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].server, kB);
  EXPECT_EQ(sent[0].epoch, 2u);
  // A's result (it only stalled) is fenced; B's, at the current epoch, ends the goal, once.
  EXPECT_FALSE(client.on_result(kGoal, kA, 1));
  EXPECT_TRUE(client.on_result(kGoal, kB, 2));
  EXPECT_FALSE(client.on_result(kGoal, kB, 2));
  EXPECT_TRUE(client.ended(kGoal));
}

TEST(DeliveryMachineTest, AGoalIsConfirmedToAServerWhoseIncarnationChanged) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_matched({kA}, 0.0, 0.0);
  client.submit(kGoal, true, kNoDeadline, 0.0, 0.0);
  client.on_event(kGoal, kA, 1, true, 0.1);
  const auto confirmed =
      of(client.on_server_state(server(kA, {{kGoal, 1}}, 1), 2.0, 2.0), DeliveryAction::kSend);
  ASSERT_EQ(confirmed.size(), 1u);
  EXPECT_EQ(confirmed[0].server, kA);
  EXPECT_EQ(confirmed[0].epoch, 2u);
  EXPECT_TRUE(
      of(client.on_server_state(server(kA, {{kGoal, 2}}, 1), 2.5, 2.5), DeliveryAction::kSend)
          .empty());
  // The same server's result of the epoch before is the same run: it counts.
  EXPECT_TRUE(client.on_result(kGoal, kA, 1));
}

TEST(DeliveryMachineTest, AGoalItsServerStopsListingIsSentAgainAtANewEpoch) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_matched({kA}, 0.0, 0.0);
  client.submit(kGoal, true, kNoDeadline, 0.0, 0.0);
  client.on_event(kGoal, kA, 1, true, 0.1);
  client.on_server_state(server(kA, {{kGoal, 1}}), 0.5, 0.5);
  client.on_server_state(server(kA), 1.0, 1.0);  // gone from its list, no result
  EXPECT_TRUE(of(client.on_tick(3.9, 3.9), DeliveryAction::kSend).empty());
  const auto sent = of(client.on_tick(4.1, 4.1), DeliveryAction::kSend);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].epoch, 2u);
}

TEST(DeliveryMachineTest, AGoalEndsAtItsDeadlineAndItsServerIsAskedToCancelIt) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_matched({kA}, 0.0, 0.0);
  client.submit(kGoal, true, 30.0, 0.0, 0.0);
  client.on_event(kGoal, kA, 1, true, 0.1);
  EXPECT_TRUE(of(client.on_tick(29.9, 29.9), DeliveryAction::kEnd).empty());
  const auto actions = client.on_tick(30.0, 30.0);
  const auto ended = of(actions, DeliveryAction::kEnd);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].end, DeliveryEnd::kTimedOut);
  const auto cancels = of(actions, DeliveryAction::kCancel);
  ASSERT_EQ(cancels.size(), 1u);
  EXPECT_EQ(cancels[0].server, kA);
  EXPECT_FALSE(client.on_result(kGoal, kA, 1));  // too late: ended once already
}

TEST(DeliveryMachineTest, ACanceledGoalWhoseServerIsLostEndsCanceledNotMoved) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_server_state(server(kB), 0.0, 0.0);
  client.on_matched({kA, kB}, 0.0, 0.0);
  client.submit(kGoal, true, kNoDeadline, 0.0, 0.0);
  const Uuid first = client.server_of(kGoal);
  client.on_event(kGoal, first, 1, true, 0.1);
  client.note_cancel(kGoal);
  const auto actions = client.on_server_lost(first, 4.0, 4.0);
  EXPECT_TRUE(of(actions, DeliveryAction::kSend).empty());
  const auto ended = of(actions, DeliveryAction::kEnd);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].end, DeliveryEnd::kCanceledLost);
}

TEST(DeliveryMachineTest, AGoalNamingNoServerWaitsForEveryKnownServersReader) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_server_state(server(kB), 0.0, 0.0);
  EXPECT_TRUE(of(client.on_matched({kA}, 0.1, 0.1), DeliveryAction::kSend).empty());
  client.submit(kGoal, false, kNoDeadline, 0.2, 0.2);
  const auto sent = of(client.on_matched({kA, kB}, 0.3, 0.3), DeliveryAction::kSend);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_TRUE(is_zero(sent[0].server));
  // The servers move it: a takeover at epoch 2 is followed, and is a failover for the client.
  client.on_event(kGoal, kA, 1, true, 0.4);
  const auto moved = of(client.on_event(kGoal, kB, 2, true, 5.0), DeliveryAction::kFailover);
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_EQ(moved[0].from, kA);
  EXPECT_EQ(client.server_of(kGoal), kB);
  EXPECT_FALSE(client.on_result(kGoal, kA, 1));
  EXPECT_TRUE(client.on_result(kGoal, kB, 2));
}

TEST(DeliveryMachineTest, AServerLostRightAfterThisClientStalledIsBelievedOnlyIfItStaysSilent) {
  DeliveryMachine client;
  client.on_server_state(server(kA), 0.0, 0.0);
  client.on_matched({kA}, 0.0, 0.0);
  client.on_tick(0.1, 0.1);
  client.submit(kGoal, true, kNoDeadline, 0.1, 0.1);
  client.on_event(kGoal, kA, 1, true, 0.2);
  // This client was stopped for 10 s; Fast DDS then tells it its server is lost.
  EXPECT_TRUE(client.on_server_lost(kA, 10.2, 10.2).empty());
  client.on_matched({kA}, 10.5, 10.5);  // it was only out of sight
  for (double t = 10.6; t < 20.0; t += 0.1)
    EXPECT_TRUE(of(client.on_tick(t, t), DeliveryAction::kFailover).empty());
  EXPECT_EQ(client.epoch_of(kGoal), 1u);
}

}  // namespace
}  // namespace graspga::dds
