// One server's share of the fleet's rules (protocol/fleet_machine.h), event by event: answers
// to goals sent again, refusals of reused ids, fencing by epochs, the hold after a stall, the
// takeover of goals naming no server, and losses told right after a stall.

#include "protocol/fleet_machine.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace graspga::dds {
namespace {

using ::testing::HasSubstr;

Uuid id(std::uint8_t n) {
  Uuid u{};
  u[0] = n;
  u[15] = static_cast<std::uint8_t>(n * 37);
  return u;
}

GoalArrival named(const Uuid& goal, const Uuid& server, std::uint32_t epoch = 1,
                  std::uint64_t fingerprint = 7, const Uuid& client = id(200)) {
  GoalArrival arrival;
  arrival.goal = goal;
  arrival.client = client;
  arrival.named = server;
  arrival.epoch = epoch;
  arrival.fingerprint = fingerprint;
  arrival.written = 100.0;
  return arrival;
}

ServerView peer(const Uuid& server, std::vector<GoalClaim> running = {},
                std::vector<GoalClaim> recent = {}) {
  ServerView view;
  view.id = server;
  view.workers = 1;
  view.unnamed_since = 0.0;
  view.running = std::move(running);
  view.recent = std::move(recent);
  return view;
}

/// Ticks the machine every 0.1 s from `from` to `to` (a control loop that is never late), with
/// the wall clock 100 s ahead, and returns every action.
std::vector<FleetAction> run(FleetMachine& fleet, double from, double to) {
  std::vector<FleetAction> actions;
  for (double t = from; t <= to + 1e-9; t += 0.1) {
    const auto more = fleet.on_tick(t, 100.0 + t);
    actions.insert(actions.end(), more.begin(), more.end());
  }
  return actions;
}

bool has(const std::vector<FleetAction>& actions, FleetAction::Kind kind, const Uuid& goal) {
  for (const auto& action : actions)
    if (action.kind == kind && action.goal == goal) return true;
  return false;
}

const Uuid kSelf = id(1);
const Uuid kPeer = id(2);
const Uuid kGoal = id(50);

TEST(FleetMachineTest, AGoalSentAgainIsAnsweredAgainNeverRefused) {
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  EXPECT_EQ(fleet.on_goal(named(kGoal, kSelf), 1.0, 101.0).kind, GoalDecision::kAccept);
  const GoalDecision again = fleet.on_goal(named(kGoal, kSelf), 1.5, 101.5);
  EXPECT_EQ(again.kind, GoalDecision::kAnswerAgain);
  EXPECT_EQ(again.epoch, 1u);
  EXPECT_FALSE(again.adopted);
  // Its result published, it is answered again still (the client may not have heard).
  run(fleet, 0.1, 2.0);
  EXPECT_TRUE(fleet.on_finished(kGoal, 2.0).publish);
  EXPECT_EQ(fleet.on_goal(named(kGoal, kSelf), 2.5, 102.5).kind, GoalDecision::kAnswerAgain);
}

TEST(FleetMachineTest, AnotherGoalUnderAUsedIdIsRefusedWithItsReason) {
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  fleet.on_goal(named(kGoal, kSelf), 1.0, 101.0);
  const GoalDecision other_client = fleet.on_goal(named(kGoal, kSelf, 1, 7, id(201)), 1.1, 101.1);
  EXPECT_EQ(other_client.kind, GoalDecision::kRejectReused);
  EXPECT_THAT(other_client.reason,
              HasSubstr("is already used by another goal of client " + to_string(id(200))));
  const GoalDecision other_content = fleet.on_goal(named(kGoal, kSelf, 1, 8), 1.2, 101.2);
  EXPECT_EQ(other_content.kind, GoalDecision::kRejectReused);
  EXPECT_THAT(other_content.reason, HasSubstr("of this client (a goal id is for one goal)"));
}

TEST(FleetMachineTest, AGoalNamingAnotherServerIsItsAndHeldElsewhere) {
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  EXPECT_EQ(fleet.on_goal(named(kGoal, kPeer), 1.0, 101.0).kind, GoalDecision::kIgnore);
  EXPECT_FALSE(fleet.holds(kGoal));
  EXPECT_TRUE(fleet.held_elsewhere(kGoal));
}

TEST(FleetMachineTest, AHigherEpochElsewhereFencesTheGoalAndOnlyANewerOneBringsItBack) {
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  fleet.on_goal(named(kGoal, kSelf), 1.0, 101.0);
  const auto actions = fleet.on_peer_state(peer(kPeer, {{kGoal, 2}}), 2.0);
  ASSERT_TRUE(has(actions, FleetAction::kWithdraw, kGoal));
  EXPECT_THAT(actions.front().reason, HasSubstr("holds it at epoch 2 (here 1)"));
  EXPECT_FALSE(fleet.holds(kGoal));
  EXPECT_FALSE(fleet.on_finished(kGoal, 2.5).publish);  // its work ends without a result
  // A late copy of an old epoch is stale; the client moving it back here is not.
  EXPECT_EQ(fleet.on_goal(named(kGoal, kSelf, 2), 3.0, 103.0).kind, GoalDecision::kIgnore);
  const GoalDecision back = fleet.on_goal(named(kGoal, kSelf, 3), 3.5, 103.5);
  EXPECT_EQ(back.kind, GoalDecision::kAccept);
  EXPECT_EQ(back.epoch, 3u);
  // Taken after a move: listed as recent, so others learn where it went.
  EXPECT_THAT(fleet.own_view().recent, ::testing::Contains(GoalClaim{kGoal, 3}));
}

TEST(FleetMachineTest, AfterAStallAResultWaitsForItsClientsConfirmation) {
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  fleet.on_goal(named(kGoal, kSelf), 1.0, 101.0);
  fleet.on_tick(1.1, 101.1);
  const auto stalled = fleet.on_tick(11.1, 111.1);  // stopped for 10 s
  ASSERT_FALSE(stalled.empty());
  EXPECT_EQ(stalled.front().kind, FleetAction::kStalled);
  EXPECT_EQ(fleet.incarnation(), 1u);
  EXPECT_TRUE(fleet.suspect(kGoal));
  EXPECT_FALSE(fleet.on_finished(kGoal, 11.2).publish);  // held
  const GoalDecision confirmed = fleet.on_goal(named(kGoal, kSelf, 2), 11.5, 111.5);
  EXPECT_EQ(confirmed.kind, GoalDecision::kAnswerAgain);
  EXPECT_TRUE(confirmed.adopted);
  EXPECT_TRUE(confirmed.release);
  EXPECT_EQ(confirmed.epoch, 2u);
}

TEST(FleetMachineTest, AGoalItsClientDoesNotConfirmAfterAStallIsGivenUp) {
  FleetTiming timing;
  FleetMachine fleet(kSelf, timing, 0.0, 0.0);
  fleet.on_goal(named(kGoal, kSelf), 1.0, 101.0);
  fleet.on_tick(1.1, 101.1);
  fleet.on_tick(11.1, 111.1);
  EXPECT_FALSE(has(run(fleet, 11.2, 11.1 + timing.confirm_s - 0.1), FleetAction::kWithdraw, kGoal));
  const auto actions = run(fleet, 11.1 + timing.confirm_s, 11.1 + timing.confirm_s + 0.2);
  ASSERT_TRUE(has(actions, FleetAction::kWithdraw, kGoal));
  EXPECT_THAT(actions.back().reason, HasSubstr("its client did not confirm it within 5 s"));
  EXPECT_FALSE(fleet.holds(kGoal));
}

TEST(FleetMachineTest, AWorkThatEndsBeforeTheControlLoopSeesTheStallIsHeldToo) {
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  fleet.on_goal(named(kGoal, kSelf), 1.0, 101.0);
  fleet.on_tick(1.1, 101.1);
  EXPECT_FALSE(fleet.on_finished(kGoal, 11.0).publish);  // the worker ran first after the stop
  EXPECT_EQ(fleet.incarnation(), 1u);
}

/// A server and its rank for a goal naming no server, among `servers`.
std::vector<Uuid> order_of(const std::vector<Uuid>& servers, const Uuid& goal) {
  std::vector<ServerView> views;
  for (const Uuid& server : servers) views.push_back(peer(server));
  return unnamed_goal_order(views, goal, 100.0);
}

TEST(FleetMachineTest, AGoalNamingNoServerIsTheOwnersAndTheNextTakesItIfTheOwnerIsSilent) {
  // Find a goal whose owner, among {self, peer}, is the peer.
  Uuid goal = kGoal;
  for (std::uint8_t n = 50; order_of({kSelf, kPeer}, goal).front() != kPeer; ++n) goal = id(n);
  FleetTiming timing;
  FleetMachine fleet(kSelf, timing, 0.0, 0.0);
  fleet.on_peer_state(peer(kPeer), 0.5);
  run(fleet, 0.1, 2.0);
  EXPECT_EQ(fleet.on_goal(named(goal, Uuid{}), 2.0, 102.0).kind, GoalDecision::kShadow);
  EXPECT_TRUE(fleet.shadows(goal));
  EXPECT_FALSE(has(run(fleet, 2.1, 2.0 + timing.claim_s - 0.1), FleetAction::kTakeOver, goal));
  auto actions = run(fleet, 2.0 + timing.claim_s, 2.0 + timing.claim_s + 0.2);
  actions.erase(
      std::remove_if(actions.begin(), actions.end(),
                     [](const FleetAction& a) { return a.kind != FleetAction::kTakeOver; }),
      actions.end());
  ASSERT_TRUE(has(actions, FleetAction::kTakeOver, goal));
  EXPECT_EQ(actions.front().epoch, 2u);
  EXPECT_THAT(actions.front().reason, HasSubstr("did not take it"));
}

TEST(FleetMachineTest, AGoalItsOwnerListsAndThenEndsIsForgottenNotTakenOver) {
  Uuid goal = kGoal;
  for (std::uint8_t n = 50; order_of({kSelf, kPeer}, goal).front() != kPeer; ++n) goal = id(n);
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  fleet.on_peer_state(peer(kPeer), 0.5);
  run(fleet, 0.1, 2.0);
  fleet.on_goal(named(goal, Uuid{}), 2.0, 102.0);
  fleet.on_peer_state(peer(kPeer, {{goal, 1}}), 2.1);
  EXPECT_FALSE(has(run(fleet, 2.1, 10.0), FleetAction::kTakeOver, goal));  // listed: no claim
  const auto ended = fleet.on_peer_state(peer(kPeer, {}, {{goal, 1}}), 10.5);
  EXPECT_TRUE(has(ended, FleetAction::kForgetShadow, goal));
  EXPECT_FALSE(fleet.shadows(goal));
}

TEST(FleetMachineTest, WhenTheOwnerOfAGoalNamingNoServerIsLostTheNextTakesItAtOnce) {
  Uuid goal = kGoal;
  for (std::uint8_t n = 50; order_of({kSelf, kPeer}, goal).front() != kPeer; ++n) goal = id(n);
  FleetMachine fleet(kSelf, {}, 0.0, 0.0);
  fleet.on_peer_state(peer(kPeer), 0.5);
  run(fleet, 0.1, 2.0);
  fleet.on_goal(named(goal, Uuid{}), 2.0, 102.0);
  fleet.on_peer_state(peer(kPeer, {{goal, 1}}), 2.1);
  run(fleet, 2.1, 3.0);
  const auto actions = fleet.on_peer_lost(kPeer, 3.0);
  ASSERT_TRUE(has(actions, FleetAction::kTakeOver, goal));
  EXPECT_EQ(actions.front().epoch, 2u);
  EXPECT_THAT(actions.front().reason, HasSubstr("was lost"));
}

TEST(FleetMachineTest, AGoalNamingNoServerBeforeThisServerSettlesIsDecidedLater) {
  FleetTiming timing;
  FleetMachine fleet(kSelf, timing, 0.0, 100.0);  // takes such goals from wall 101
  EXPECT_EQ(fleet.on_goal(named(kGoal, Uuid{}), 0.2, 100.2).kind, GoalDecision::kDefer);
  EXPECT_TRUE(fleet.on_tick(0.5, 100.5).empty());
  EXPECT_TRUE(fleet.on_tick(0.9, 100.9).empty());
  EXPECT_TRUE(has(fleet.on_tick(1.2, 101.2), FleetAction::kRetryDeferred, Uuid{}));
}

TEST(FleetMachineTest, APeersLossToldRightAfterAStallIsBelievedOnlyIfItStaysSilent) {
  Uuid goal = kGoal;
  for (std::uint8_t n = 50; order_of({kSelf, kPeer}, goal).front() != kPeer; ++n) goal = id(n);
  FleetTiming timing;
  FleetMachine fleet(kSelf, timing, 0.0, 0.0);
  fleet.on_peer_state(peer(kPeer, {{goal, 1}}), 0.5);
  fleet.on_goal(named(goal, Uuid{}), 0.6, 100.6);
  fleet.on_tick(0.7, 100.7);
  fleet.on_tick(10.7, 110.7);                            // this server was stopped
  EXPECT_TRUE(fleet.on_peer_lost(kPeer, 10.8).empty());  // not believed yet
  fleet.on_peer_state(peer(kPeer, {{goal, 1}}), 11.5);   // it was only out of sight
  EXPECT_FALSE(has(run(fleet, 11.6, 20.0), FleetAction::kTakeOver, goal));
  // A second stall, and this time the peer stays silent: its goal is taken over.
  fleet.on_tick(30.0, 130.0);
  EXPECT_TRUE(fleet.on_peer_lost(kPeer, 30.1).empty());
  EXPECT_TRUE(has(run(fleet, 30.2, 40.0), FleetAction::kTakeOver, goal));
}

TEST(FleetMachineTest, TheLowestLiveIdAnswersForGoalsNoServerHolds) {
  FleetMachine low(id(1), {}, 0.0, 0.0), high(id(9), {}, 0.0, 0.0);
  low.on_peer_state(peer(id(9)), 0.1);
  high.on_peer_state(peer(id(1)), 0.1);
  EXPECT_TRUE(low.default_replier());
  EXPECT_FALSE(high.default_replier());
  run(high, 0.1, 5.0);
  high.on_peer_lost(id(1), 5.0);
  EXPECT_TRUE(high.default_replier());
}

}  // namespace
}  // namespace graspga::dds
