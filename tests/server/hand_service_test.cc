// Hands over DDS (docs/hands.md): a goal naming a bundled hand gets the same hand
// configurations as offline, to the bit; a hand file or a hand of other fingers is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/request/run_record.h"
#include "core/search/planner.h"
#include "graspga_client.h"
#include "hand/fitting/grasp_hand_fit.h"
#include "hand/model/bundled_hands.h"
#include "protocol/goal_conversion.h"
#include "server_process.h"
#include "test_goals.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using client::Acceptance;
using client::Client;
using testing::goal_for;
using testing::object;
using testing::small_search;

TEST(HandServiceTest, AnAllegroGoalGetsTheOfflineHandsToTheBit) {
  const int domain = 120;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();
  LoadedObject duck = object("duck", 1200, 1);
  duck.points.positions *= size_factor(duck.points.positions, 1.0, 0.08);
  PlanParameters search = small_search(1, 100, 30);
  search.search.method = SearchMethod::kClimb;
  search.hand_name = "allegro4";
  search.hand_candidates = 60;
  search.top_k = 5;
  const auto handle = client.submit(goal_for(duck, search));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted) << handle->rejection_reason();
  const auto result = handle->wait_result(120s);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status(), dds::kStatusSucceeded) << result->result().message();

  const GraspProblem problem(duck.points, search.contact_model);
  Random rng(search.search.seed);
  const SearchResult offline =
      plan_search(problem, search.search, search.hand, EvaluatorKind::kFast, rng);
  const RunRecord expected = make_run_record(
      "duck", "builtin:duck", problem, search, offline, 0.0, {},
      hand::grasp_hand_fit(hand::bundled_hand("allegro4"), problem.points(), search), "allegro4");
  const auto& got = result->result();
  ASSERT_TRUE(expected.hand_fits);
  EXPECT_EQ(got.hand_tried(), expected.hand_fits->tried);
  EXPECT_EQ(got.hand_fitted(), expected.hand_fits->fitted);
  ASSERT_GT(expected.grasps.size(), 0u);
  ASSERT_EQ(got.grasps().size(), expected.grasps.size());
  for (std::size_t i = 0; i < expected.grasps.size(); ++i) {
    const GraspRecord g = dds::from_wire_grasp(got.grasps()[i]);
    ASSERT_TRUE(g.hand) << "rank " << i;
    const HandConfiguration& want = *expected.grasps[i].hand;
    EXPECT_EQ(g.indices, expected.grasps[i].indices);
    EXPECT_EQ(g.hand->hand, "allegro4");
    EXPECT_EQ(g.hand->palm.position, want.palm.position);
    EXPECT_EQ(g.hand->palm.orientation.coeffs(), want.palm.orientation.coeffs());
    EXPECT_EQ(g.hand->joint_names, want.joint_names);
    EXPECT_EQ(g.hand->joint_positions, want.joint_positions);
    EXPECT_EQ(g.hand->pre_grasp_positions, want.pre_grasp_positions);
    EXPECT_EQ(g.hand->fingers, want.fingers);
    EXPECT_EQ(g.hand->tip_distances, want.tip_distances);
    EXPECT_EQ(g.hand->clearance, want.clearance);
  }
}

TEST(HandServiceTest, AHandFileOrAHandOfOtherFingersIsRefusedByName) {
  const int domain = 121;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();
  const LoadedObject torus = object("torus", 300, 1);
  // Each hand a goal may name wrongly, and the reason the server gives.
  const std::vector<std::pair<std::string, std::string>> refusals = {
      {"hands/mine.yaml", "hand: 'hands/mine.yaml' is a file; a server takes bundled hands only"},
      {"barrett3", "hand: barrett3 has 3 fingers, the request 4 (set fingers to 3)"},
      {"shadow", "hand: no bundled hand 'shadow' (allegro4 or barrett3)"}};
  for (const auto& [hand, reason] : refusals) {
    PlanParameters search = small_search(1);
    search.hand_name = hand;
    const auto handle = client.submit(goal_for(torus, search));
    ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kRejected) << hand;
    EXPECT_THAT(handle->rejection_reason(), ::testing::HasSubstr(reason));
  }
}

}  // namespace
}  // namespace graspga
