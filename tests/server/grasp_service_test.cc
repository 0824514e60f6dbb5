// The DDS service end to end: a real graspga-server process per test, on its own domain id,
// and real client participants in this process.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/search.h"
#include "graspga_client.h"
#include "io/object_source.h"
#include "io/run_json.h"
#include "server_process.h"
#include "test_goals.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using client::Acceptance;
using client::Client;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kUdpOnly = std::string(GRASPGA_PROFILES_DIR) + "/udp_only.xml";
const std::string kLargeSamples = std::string(GRASPGA_PROFILES_DIR) + "/large_samples.xml";

using testing::goal_for;
using testing::object;
using testing::small_search;

/// Collects every feedback of a goal until its result.
struct Finished {
  std::vector<client::Feedback> feedback;
  client::ResultMessage result;
};

Finished finish(client::GoalHandle& handle, std::chrono::milliseconds timeout = 60s) {
  Finished out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    while (auto f = handle.next_feedback(0ms)) out.feedback.push_back(*f);
    if (auto r = handle.wait_result(50ms)) {
      while (auto f = handle.next_feedback(0ms)) out.feedback.push_back(*f);
      out.result = *r;
      return out;
    }
  }
  ADD_FAILURE() << "no result within the timeout";
  return out;
}

class GraspServiceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GraspServiceTest, DuckRunStreamsEveryGenerationAndMatchesOffline) {
  const int domain = GetParam().empty() ? 101 : 102;
  std::vector<std::string> args{"--workers", "1"};
  if (!GetParam().empty()) args.insert(args.end(), {"--profile", GetParam()});
  testing::ServerProcess server(domain, args);
  Client client(domain, "graspga/plan_grasps", GetParam());
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();

  const LoadedObject duck = object("duck", 1200, 7);
  const PlanParameters search = small_search(7, 40, 12);
  const auto handle = client.submit(goal_for(duck, search));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted) << handle->rejection_reason();
  const Finished run = finish(*handle);
  EXPECT_EQ(run.result.status(), dds::kStatusSucceeded) << run.result.result().message();
  EXPECT_EQ(handle->status(), dds::kStatusSucceeded);

  ASSERT_EQ(run.feedback.size(), 13u);  // generations 0..12, every one
  for (std::size_t g = 0; g < run.feedback.size(); ++g) {
    EXPECT_EQ(run.feedback[g].generation(), static_cast<int>(g));
    EXPECT_EQ(run.feedback[g].evaluations(), static_cast<std::int64_t>(40 * (g + 1)));
  }

  // The same search offline, in this process.
  const auto [offline, expected] = testing::plan_offline(duck, search);
  const auto& got = run.result.result();
  ASSERT_EQ(got.grasps().size(), expected.size());
  ASSERT_GT(expected.size(), 0u);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const GraspRecord record = dds::from_wire_grasp(got.grasps()[i]);
    EXPECT_EQ(record.indices, expected[i].indices);
    EXPECT_EQ(record.epsilon, expected[i].epsilon);  // bit for bit
    EXPECT_EQ(record.contacts[2], expected[i].contacts[2]);
  }
  EXPECT_EQ(got.unique_force_closure(), offline.archive.size());
  EXPECT_EQ(got.evaluations(), offline.evaluations);
  ASSERT_EQ(got.generations().size(), offline.generations.size());
  EXPECT_EQ(got.generations().back().mean_fitness(), offline.generations.back().mean_fitness);
  EXPECT_EQ(run.feedback.back().best_epsilon(), expected.front().epsilon);
  EXPECT_THAT(server.log(), HasSubstr("accepted: duck, 1200 points, ga 40 x 12"));
}

INSTANTIATE_TEST_SUITE_P(Transports, GraspServiceTest, ::testing::Values("", kUdpOnly),
                         [](const auto& info) {
                           return info.param.empty() ? "Default" : "UdpOnly";
                         });

TEST(GraspServiceTest, ExploreMethodRunsOverDdsAsOffline) {
  const int domain = 112;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();
  const LoadedObject torus = object("torus", 600, 9);
  PlanParameters search = small_search(9, 50, 10);
  search.search.method = SearchMethod::kExplore;
  const auto handle = client.submit(goal_for(torus, search));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted) << handle->rejection_reason();
  const Finished run = finish(*handle);
  ASSERT_EQ(run.result.status(), dds::kStatusSucceeded) << run.result.result().message();

  const GraspProblem problem(torus.points, ContactModel{});
  const auto evaluator = make_evaluator(problem, EvaluatorKind::kFast);
  Random rng(search.search.seed);
  const SearchResult offline = run_search(*evaluator, problem.points(), search.search, rng);
  const auto& got = run.result.result();
  EXPECT_EQ(got.unique_force_closure(), offline.archive.size());
  EXPECT_EQ(got.evaluations(), offline.evaluations);
  const auto expected = best_grasp_records(offline.archive, problem.points(), 10);
  ASSERT_EQ(got.grasps().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(dds::from_wire_grasp(got.grasps()[i]).indices, expected[i].indices);
  }
  EXPECT_THAT(server.log(), HasSubstr("explore 50 x 10"));
}

TEST(GraspServiceTest, ClimbWithQualityMeasuresRunsOverDdsAsOffline) {
  // The climb search, the volume and the robust epsilon, sorted by the robust 10th percentile:
  // the server's grasps and figures are the offline record's, to the bit.
  const int domain = 118;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();
  const LoadedObject torus = object("torus", 600, 4);
  PlanParameters search = small_search(4, 50, 10);
  search.search.method = SearchMethod::kClimb;
  search.measures.volume = Toggle::kOn;
  search.measures.robust_samples = 16;
  search.measures.robust_radius = 0.05;
  search.measures.sort_by = GraspSortKey::kRobustP10;
  const auto handle = client.submit(goal_for(torus, search));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted) << handle->rejection_reason();
  const Finished run = finish(*handle);
  ASSERT_EQ(run.result.status(), dds::kStatusSucceeded) << run.result.result().message();

  const GraspProblem problem(torus.points, search.contact_model);
  Random rng(search.search.seed);
  const SearchResult offline =
      plan_search(problem, search.search, search.hand, EvaluatorKind::kFast, rng);
  const RunRecord expected =
      make_run_record("torus", "builtin:torus", problem, search, offline, 0.0);
  const auto& got = run.result.result();
  ASSERT_EQ(got.grasps().size(), expected.grasps.size());
  ASSERT_FALSE(expected.grasps.empty());
  for (std::size_t i = 0; i < expected.grasps.size(); ++i) {
    const GraspRecord g = dds::from_wire_grasp(got.grasps()[i], search.measures);
    EXPECT_EQ(g.indices, expected.grasps[i].indices) << "rank " << i;
    EXPECT_EQ(g.epsilon, expected.grasps[i].epsilon);
    EXPECT_EQ(g.measures.volume, expected.grasps[i].measures.volume);
    EXPECT_EQ(g.measures.robust_mean, expected.grasps[i].measures.robust_mean);
    EXPECT_EQ(g.measures.robust_p10, expected.grasps[i].measures.robust_p10);
  }
  EXPECT_THAT(server.log(), HasSubstr("climb 50 x 10"));
}

TEST(GraspServiceTest, AThreeFingerHandOnATableRunsOverDdsAsOffline) {
  const int domain = 117;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();
  const LoadedObject duck = object("duck", 800, 5);
  PlanParameters search = small_search(5, 40, 10);
  search.search.fingers = 3;
  search.contact_model.friction_half_angle_deg = 20.0;
  // The duck stands on a table (its y is up): nothing within 0.05 of its lowest point.
  const double floor = duck.points.positions.row(1).minCoeff() + 0.05;
  search.hand.excluded_halfspaces.push_back({Eigen::Vector3d(0, -1, 0), -floor});
  search.hand.max_span = 1.0;
  search.frame_id = "table";
  search.unit = LengthUnit::kMillimetre;
  const auto handle = client.submit(goal_for(duck, search));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted) << handle->rejection_reason();
  const Finished run = finish(*handle);
  ASSERT_EQ(run.result.status(), dds::kStatusSucceeded) << run.result.result().message();
  const auto& got = run.result.result();
  EXPECT_EQ(got.frame_id(), "table");
  EXPECT_EQ(got.unit(), "mm");
  const auto [offline, expected] = testing::plan_offline(duck, search);
  ASSERT_GT(expected.size(), 0u);
  ASSERT_EQ(got.grasps().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const GraspRecord record = dds::from_wire_grasp(got.grasps()[i]);
    EXPECT_EQ(record.indices, expected[i].indices);
    EXPECT_EQ(record.epsilon, expected[i].epsilon);
    EXPECT_EQ(record.pose.position, expected[i].pose.position);
    EXPECT_EQ(record.pose.orientation.coeffs(), expected[i].pose.orientation.coeffs());
    EXPECT_EQ(constraint_violation(search.hand, duck.points, record.indices), "");
  }
  for (const auto& feedback : run.feedback) EXPECT_EQ(feedback.best_grasp().indices().size(), 3u);
}

TEST(GraspServiceTest, FourConcurrentClientsEachSeeOnlyTheirFeedback) {
  const int domain = 103;
  testing::ServerProcess server(domain, {"--workers", "2"});
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < 4; ++i) clients.push_back(std::make_unique<Client>(domain));
  for (auto& c : clients) ASSERT_TRUE(c->wait_for_server(10s));
  std::vector<std::shared_ptr<client::GoalHandle>> handles;
  for (int i = 0; i < 4; ++i) {
    handles.push_back(clients[static_cast<std::size_t>(i)]->submit(
        goal_for(object("ellipsoid42", 300, 20 + static_cast<std::uint64_t>(i)),
                 small_search(20 + static_cast<std::uint64_t>(i), 20, 5 + i))));
  }
  for (int i = 0; i < 4; ++i) {
    const Finished run = finish(*handles[static_cast<std::size_t>(i)]);
    EXPECT_EQ(run.result.status(), dds::kStatusSucceeded);
    EXPECT_EQ(run.feedback.size(), static_cast<std::size_t>(6 + i)) << "client " << i;
    EXPECT_EQ(run.result.result().generations().size(), static_cast<std::size_t>(6 + i));
  }
}

TEST(GraspServiceTest, CancelStopsARunningGoalWithinAGeneration) {
  const int domain = 104;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s));
  const auto handle = client.submit(goal_for(object("torus", 600, 3), small_search(3, 30, 100000)));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted);
  ASSERT_TRUE(handle->next_feedback(20s).has_value());
  const auto outcome = handle->cancel(10s);
  EXPECT_EQ(outcome.return_code, dds::kCancelErrorNone);
  ASSERT_EQ(outcome.goals_canceling.size(), 1u);
  EXPECT_EQ(outcome.goals_canceling[0], handle->id());
  const auto result = handle->wait_result(10s);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status(), dds::kStatusCanceled);
  EXPECT_THAT(result->result().message(), HasSubstr("canceled on request after"));
  EXPECT_LT(result->result().generations().size(), 100000u);
  EXPECT_EQ(result->result().generations().size(),
            static_cast<std::size_t>(result->result().evaluations() / 30));
  // Canceling again: the goal has ended.
  EXPECT_EQ(handle->cancel(5s).return_code, dds::kCancelErrorGoalTerminated);
}

bool tracked_goals_become(const Client& client, std::size_t count,
                          std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (client.tracked_goals() != count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// A long-lived client forgets an ended goal with its last handle; the soak's clients grew by
// about 9 kB a goal before (results and untaken feedback kept for ever).
TEST(GraspServiceTest, AnEndedGoalIsForgottenWithItsLastHandle) {
  const int domain = 116;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s));
  const LoadedObject torus = object("torus", 300, 3);
  auto finished = client.submit(goal_for(torus, small_search(3)));
  ASSERT_TRUE(finished->wait_result(10s).has_value());
  EXPECT_EQ(client.tracked_goals(), 1u);  // its handle can still read it
  finished.reset();
  // Feedback still queued for the goal's callback holds it a moment longer.
  EXPECT_TRUE(tracked_goals_become(client, 0u, 10s));

  // A running goal is kept without a handle, until it ends.
  auto running = client.submit(goal_for(torus, small_search(3, 30, 100000)));
  ASSERT_EQ(running->wait_accepted(10s), Acceptance::kAccepted);
  running.reset();
  EXPECT_EQ(client.tracked_goals(), 1u);
  EXPECT_EQ(client.cancel_all(10s).return_code, dds::kCancelErrorNone);
  EXPECT_TRUE(tracked_goals_become(client, 0u, 10s));
}

TEST(GraspServiceTest, AClientClosedWithAGoalInFlightEndsCleanly) {
  // Closing while the dispatcher thread sends or resends a goal: its writer must outlive that
  // thread, and a write that fails there must not end the process (it aborted about once in
  // eight closes before).
  const int domain = 119;
  testing::ServerProcess server(domain, {"--workers", "1"});
  const LoadedObject torus = object("torus", 100, 3);
  for (int round = 0; round < 40; ++round) {
    Client client(domain);
    ASSERT_TRUE(client.wait_for_server(10s)) << "round " << round;
    auto goal = client.submit(goal_for(torus, small_search(3, 4, 1)));
    ASSERT_NE(goal, nullptr);
  }
  Client last(domain);
  ASSERT_TRUE(last.wait_for_server(10s));
  auto goal = last.submit(goal_for(torus, small_search(3, 4, 1)));
  EXPECT_TRUE(goal->wait_result(10s).has_value());  // and the server serves on
}

TEST(GraspServiceTest, CancelOfAQueuedGoalAndBeforeAcceptanceAndOfAnUnknownGoal) {
  const int domain = 105;
  testing::ServerProcess server(domain, {"--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s));
  const auto busy = client.submit(goal_for(object("torus", 600, 4), small_search(4, 30, 100000)));
  ASSERT_EQ(busy->wait_accepted(10s), Acceptance::kAccepted);
  // Submitted and canceled at once, before its acceptance is known: it is queued behind `busy`.
  const auto queued = client.submit(goal_for(object("torus", 600, 5), small_search(5)));
  EXPECT_EQ(queued->cancel(10s).return_code, dds::kCancelErrorNone);
  const auto result = queued->wait_result(10s);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status(), dds::kStatusCanceled);
  EXPECT_THAT(result->result().message(), HasSubstr("before it started"));
  EXPECT_EQ(result->result().evaluations(), 0);

  const auto stranger = client.attach(dds::make_uuid());
  EXPECT_EQ(stranger->cancel(4s).return_code, dds::kCancelErrorUnknownGoal);
  Client other(domain);
  ASSERT_TRUE(other.wait_for_server(10s));
  // cancel_all of a client with no goals cancels nothing (rclcpp answers ERROR_REJECTED).
  EXPECT_EQ(other.cancel_all(5s).return_code, dds::kCancelErrorRejected);
  EXPECT_EQ(client.cancel_all(5s).goals_canceling.size(), 1u);  // `busy`
  EXPECT_EQ(busy->wait_result(10s)->status(), dds::kStatusCanceled);
}

TEST(GraspServiceTest, EveryBadGoalIsRejectedAndTheServerKeepsServing) {
  const int domain = 106;
  testing::ServerProcess server(domain, {"--max-points", "500"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s));
  const LoadedObject torus = object("torus", 200, 6);
  auto expect_rejected = [&](client::Goal goal, const std::string& reason) {
    const auto handle = client.submit(std::move(goal));
    EXPECT_EQ(handle->wait_accepted(10s), Acceptance::kRejected) << reason;
    EXPECT_THAT(handle->rejection_reason(), HasSubstr(reason));
  };
  auto goal = goal_for(torus, small_search(6));
  goal.target().positions().resize(9);
  goal.target().normals().resize(9);
  expect_rejected(goal, "has 3 points; a 4-finger grasp needs at least 4");
  goal = goal_for(torus, small_search(6));
  goal.target().positions()[0] = std::nan("");
  expect_rejected(goal, "position of point 0 is not finite");
  goal = goal_for(torus, small_search(6));
  goal.target().normals().resize(30);
  expect_rejected(goal, "has 10 normals for 200 points");
  goal = goal_for(torus, small_search(6));
  goal.target().normals()[6] = goal.target().normals()[7] = goal.target().normals()[8] = 0.0;
  expect_rejected(goal, "normal of point 2 is zero");
  expect_rejected(goal_for(object("torus", 600, 6), small_search(6)),
                  "has 600 points, more than the server's limit of 500");
  expect_rejected(goal_for(torus, small_search(6, 1)), "population: 1 is outside [2, 1000000]");
  expect_rejected(goal_for(torus, small_search(6, 10, 0)),
                  "generations: 0 is outside [1, 1000000]");
  goal = goal_for(torus, small_search(6));
  goal.search().crossover_probability(2.0);
  expect_rejected(goal, "crossover_probability: 2 is outside [0, 1]");
  goal = goal_for(torus, small_search(6));
  goal.contact_model().friction_half_angle_deg(95.0);
  expect_rejected(goal, "friction_half_angle_deg: 95 deg is outside (0, 90)");
  goal = goal_for(torus, small_search(6));
  goal.contact_model().cone_edges(2);
  expect_rejected(goal, "cone_edges: 2 is outside [3, 64]");

  const auto first = client.submit(goal_for(torus, small_search(6)));
  EXPECT_EQ(first->wait_accepted(10s), Acceptance::kAccepted);
  Client again(domain);
  ASSERT_TRUE(again.wait_for_server(10s));
  // Another client's goal under a used id is refused; the same goal sent again is not.
  const auto duplicate = again.submit(goal_for(torus, small_search(6)), first->id());
  EXPECT_EQ(duplicate->wait_accepted(10s), Acceptance::kRejected);
  EXPECT_THAT(duplicate->rejection_reason(),
              HasSubstr("goal id " + dds::to_string(first->id()) +
                        " is already used by another goal of client " +
                        dds::to_string(client.client_id())));
  // The original goal is unaffected and the server still serves.
  EXPECT_EQ(finish(*first).result.status(), dds::kStatusSucceeded);
  EXPECT_THAT(server.log(), HasSubstr("rejected: population: 1 is outside [2, 1000000]"));
}

TEST(GraspServiceTest, GoalsBeyondTheQueueAreRejected) {
  const int domain = 107;
  testing::ServerProcess server(domain, {"--workers", "1", "--max-queued", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s));
  const LoadedObject torus = object("torus", 300, 7);
  const auto running = client.submit(goal_for(torus, small_search(7, 30, 100000)));
  ASSERT_EQ(running->wait_accepted(10s), Acceptance::kAccepted);
  ASSERT_TRUE(running->next_feedback(20s).has_value());  // it left the queue
  const auto waiting = client.submit(goal_for(torus, small_search(8)));
  EXPECT_EQ(waiting->wait_accepted(10s), Acceptance::kAccepted);
  const auto refused = client.submit(goal_for(torus, small_search(9)));
  EXPECT_EQ(refused->wait_accepted(10s), Acceptance::kRejected);
  EXPECT_THAT(refused->rejection_reason(), HasSubstr("the queue is full: 1 goals are waiting"));
  client.cancel_all(5s);
}

TEST(GraspServiceTest, ALateClientStillGetsTheResult) {
  const int domain = 108;
  testing::ServerProcess server(domain);
  dds::Uuid id;
  client::ResultMessage first_result;
  {
    Client early(domain);
    ASSERT_TRUE(early.wait_for_server(10s));
    const auto handle = early.submit(goal_for(object("ellipsoid42", 300, 8), small_search(8)));
    id = handle->id();
    first_result = finish(*handle).result;
  }
  Client late(domain);
  ASSERT_TRUE(late.wait_for_server(10s));
  const auto handle = late.attach(id);
  const auto result = handle->wait_result(10s);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status(), dds::kStatusSucceeded);
  EXPECT_EQ(result->result().grasps(), first_result.result().grasps());
  EXPECT_EQ(handle->wait_accepted(1s), Acceptance::kAccepted);
}

// Expiring a result disposes and unregisters its instance on the client's writer. Fast DDS
// 2.9's readers in DYNAMIC_RESERVE memory mode never accepted that key-only change, and every
// later result of the writer queued behind it: the second goal here never got its result.
TEST(GraspServiceTest, ResultsStillArriveAfterEarlierOnesExpire) {
  const int domain = 114;
  testing::ServerProcess server(domain, {"--result-expiry", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();
  const LoadedObject ellipsoid = object("ellipsoid42", 300, 8);
  for (int goal = 0; goal < 3; ++goal) {
    const auto handle = client.submit(goal_for(ellipsoid, small_search(8 + goal)));
    const auto result = handle->wait_result(10s);
    ASSERT_TRUE(result.has_value()) << "goal " << goal << " got no result; log:\n" << server.log();
    EXPECT_EQ(result->status(), dds::kStatusSucceeded);
    // Until the server has expired this goal's result (1 s after it ended, checked every
    // 100 ms or so), so the next goal's result is written after a dispose and an unregister.
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    const std::string expired = "goal " + dds::to_string(handle->id()) + " result expired";
    while (server.log().find(expired) == std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(50ms);
    }
    ASSERT_THAT(server.log(), HasSubstr(expired));
  }
}

TEST(GraspServiceTest, BeyondMaxResultsTheOldestResultsExpireFirst) {
  const int domain = 115;
  testing::ServerProcess server(domain, {"--max-results", "2", "--workers", "1"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s)) << server.log();
  const LoadedObject ellipsoid = object("ellipsoid42", 300, 8);
  std::vector<dds::Uuid> ids;
  for (int goal = 0; goal < 4; ++goal) {
    const auto handle = client.submit(goal_for(ellipsoid, small_search(20 + goal)));
    const auto result = handle->wait_result(10s);
    ASSERT_TRUE(result.has_value()) << "goal " << goal << "; log:\n" << server.log();
    ids.push_back(handle->id());
  }
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  const std::string second_expired =
      "goal " + dds::to_string(ids[1]) + " result expired (more than 2 finished goals kept)";
  while (server.log().find(second_expired) == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
  }
  const std::string log = server.log();
  EXPECT_THAT(log, HasSubstr("goal " + dds::to_string(ids[0]) +
                             " result expired (more than 2 finished goals kept)"));
  EXPECT_THAT(log, HasSubstr(second_expired));
  for (int goal = 2; goal < 4; ++goal) {
    EXPECT_THAT(log, Not(HasSubstr("goal " + dds::to_string(ids[goal]) + " result expired")));
  }
  // A late reader is still sent the two kept results, and nothing of the expired ones.
  Client late(domain);
  ASSERT_TRUE(late.wait_for_server(10s));
  EXPECT_TRUE(late.attach(ids[3])->wait_result(10s).has_value());
  EXPECT_FALSE(late.attach(ids[0])->wait_result(2s).has_value());
}

TEST(GraspServiceTest, AKilledServerIsReportedWithinTheLeaseAndTheGrace) {
  const int domain = 109;
  auto server = std::make_unique<testing::ServerProcess>(domain);
  Client client(domain);
  client.set_server_grace(2s);  // no server comes back: reported after the lease and the grace
  ASSERT_TRUE(client.wait_for_server(10s));
  const auto handle = client.submit(goal_for(object("torus", 300, 9), small_search(9, 30, 100000)));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted);
  ASSERT_TRUE(handle->next_feedback(20s).has_value());
  server->signal(SIGKILL);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(
      {
        try {
          handle->wait_result(30s);
        } catch (const client::ServerLost& lost) {
          EXPECT_THAT(lost.what(), HasSubstr("lost the graspga server"));
          EXPECT_THAT(lost.what(), HasSubstr("no server came back within 2 s"));
          throw;
        }
      },
      client::ServerLost);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);  // lease 3 s, grace 2 s, margin
}

TEST(GraspServiceTest, SigtermCancelsRunningGoalsPublishesTheirResultsAndExitsZero) {
  const int domain = 110;
  testing::ServerProcess server(domain);
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s));
  const auto handle =
      client.submit(goal_for(object("torus", 300, 10), small_search(10, 30, 100000)));
  ASSERT_EQ(handle->wait_accepted(10s), Acceptance::kAccepted);
  ASSERT_TRUE(handle->next_feedback(20s).has_value());
  server.signal(SIGTERM);
  const auto result = handle->wait_result(10s);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status(), dds::kStatusCanceled);
  EXPECT_THAT(result->result().message(),
              HasSubstr("server shut down with no other server to hand it over to after"));
  EXPECT_GT(result->result().evaluations(), 0);
  EXPECT_EQ(server.wait(10s), 0) << server.log();
  EXPECT_THAT(server.log(), HasSubstr("received SIGTERM"));
}

TEST(GraspServiceTest, GoalsWithoutNormalsGetEstimatedInwardNormals) {
  const int domain = 111;
  testing::ServerProcess server(domain);
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(10s));
  const LoadedObject ellipsoid = object("ellipsoid42", 800, 11);
  const auto handle = client.submit(goal_for(ellipsoid, small_search(11), false));
  const Finished run = finish(*handle);
  ASSERT_EQ(run.result.status(), dds::kStatusSucceeded) << run.result.result().message();
  const auto& normals = run.result.result().estimated_normals();
  ASSERT_EQ(normals.size(), 3u * 800u);
  const Eigen::Map<const Eigen::Matrix3Xd> estimated(normals.data(), 3, 800);
  Eigen::Index agree = 0;
  for (Eigen::Index i = 0; i < 800; ++i)
    agree += estimated.col(i).dot(ellipsoid.points.normals.col(i)) > 0.9;
  EXPECT_GT(agree, 700);  // faceted: edges of the 42 faces blur the estimate
}

TEST(GraspServiceTest, LargeObjectsArriveAndRun) {
  for (const auto& [points, profile, domain] :
       {std::tuple<Eigen::Index, std::string, int>{100000, "", 112},
        std::tuple<Eigen::Index, std::string, int>{1000000, kLargeSamples, 113}}) {
    testing::ServerProcess server(domain, profile.empty()
                                              ? std::vector<std::string>{}
                                              : std::vector<std::string>{"--profile", profile});
    Client client(domain, "graspga/plan_grasps", profile);
    ASSERT_TRUE(client.wait_for_server(10s));
    const LoadedObject ellipsoid = object("ellipsoid42", points, 12);
    const auto handle = client.submit(goal_for(ellipsoid, small_search(12, 10, 2)));
    EXPECT_EQ(handle->wait_accepted(30s), Acceptance::kAccepted) << points << " points";
    const Finished run = finish(*handle, 120s);
    EXPECT_EQ(run.result.status(), dds::kStatusSucceeded) << run.result.result().message();
    EXPECT_EQ(run.result.result().evaluations(), 30);
  }
}

}  // namespace
}  // namespace graspga
