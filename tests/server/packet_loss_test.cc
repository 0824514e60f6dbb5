// The service over a lossy network: GRASPGA_TEST_PACKET_LOSS makes every participant of the
// graspga-server process and of this one send over Fast DDS's test UDPv4 transport, dropping
// that share of the datagrams each sends (discovery included). Reliable topics repair the
// losses; these tests check that nothing is lost for it and nothing hangs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <set>
#include <thread>

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/search.h"
#include "graspga_client.h"
#include "protocol/participant.h"
#include "server_process.h"
#include "test_goals.h"
#include "tests/common/run_command.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using client::Acceptance;
using client::Client;
using ::testing::HasSubstr;

/// Sets GRASPGA_TEST_PACKET_LOSS for the test (this process and the servers it starts).
class PacketLoss {
 public:
  explicit PacketLoss(int percent) {
    ::setenv(dds::kTestPacketLossVariable, std::to_string(percent).c_str(), 1);
  }
  ~PacketLoss() { ::unsetenv(dds::kTestPacketLossVariable); }
};

class PacketLossTest : public ::testing::TestWithParam<int> {};

TEST_P(PacketLossTest, FiftyGoalsCompleteWithEveryGenerationAndTheOfflineGrasps) {
  const int percent = GetParam();
  const PacketLoss loss(percent);
  const int domain = percent == 10 ? 156 : 157;
  testing::ServerProcess server(domain, {"--workers", "2", "--max-queued", "100"});
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(20s)) << server.log();

  const LoadedObject torus = testing::object("torus", 300, 5);
  const int goals = 50;
  const int generations = 10;
  std::vector<std::shared_ptr<client::GoalHandle>> handles;
  for (int i = 0; i < goals; ++i) {
    handles.push_back(client.submit(testing::goal_for(
        torus, testing::small_search(static_cast<std::uint64_t>(i + 1), 20, generations))));
  }
  const GraspProblem problem(torus.points, ContactModel{});
  const auto evaluator = make_evaluator(problem, EvaluatorKind::kFast);
  int complete = 0;
  int feedback_received = 0;
  int feedback_missed = 0;
  const auto deadline = std::chrono::steady_clock::now() + 50s;
  for (int i = 0; i < goals; ++i) {
    auto& handle = *handles[static_cast<std::size_t>(i)];
    std::set<int> seen;
    std::optional<client::ResultMessage> result;
    while (!result && std::chrono::steady_clock::now() < deadline) {
      while (auto f = handle.next_feedback(0ms)) seen.insert(f->generation());
      result = handle.wait_result(50ms);
    }
    while (auto f = handle.next_feedback(0ms)) seen.insert(f->generation());
    ASSERT_TRUE(result) << "goal " << i << " has no result at " << percent << " % loss";
    EXPECT_EQ(result->status(), dds::kStatusSucceeded) << result->result().message();

    // The result is whole: every generation, and the grasps the same search finds offline.
    PlanParameters search =
        testing::small_search(static_cast<std::uint64_t>(i + 1), 20, generations);
    Random rng(search.search.seed);
    const SearchResult offline = run_search(*evaluator, problem.size(), search.search, rng);
    const auto expected = best_grasp_records(offline.archive, problem.points(), 10);
    const auto& got = result->result();
    ASSERT_EQ(got.generations().size(), static_cast<std::size_t>(generations + 1));
    ASSERT_EQ(got.grasps().size(), expected.size());
    bool same = true;
    for (std::size_t k = 0; k < expected.size(); ++k) {
      same &= dds::from_wire_grasp(got.grasps()[k]).indices == expected[k].indices &&
              got.grasps()[k].epsilon() == expected[k].epsilon;
    }
    EXPECT_TRUE(same) << "goal " << i;
    complete += same && got.generations().size() == offline.generations.size();
    feedback_received += static_cast<int>(seen.size());
    feedback_missed += generations + 1 - static_cast<int>(seen.size());
  }
  EXPECT_EQ(complete, goals);
  // Figures for docs/dds-contract.md ("Lossy networks"); feedback gaps are not failures, the
  // result fills them (the recorder does).
  std::printf("%d %% loss: %d goals, %d results complete, feedback %d received, %d missed\n",
              percent, goals, complete, feedback_received, feedback_missed);
}

INSTANTIATE_TEST_SUITE_P(Loss, PacketLossTest, ::testing::Values(10, 30),
                         [](const auto& info) { return std::to_string(info.param) + "Percent"; });

/// Waits until the server's log has accepted `count` goals.
bool accepted_in_log(const testing::ServerProcess& server, int count,
                     std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string log = server.log();
    int found = 0;
    for (auto at = log.find(" accepted: "); at != std::string::npos;
         at = log.find(" accepted: ", at + 1))
      ++found;
    if (found >= count) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

/// A burst of four graspga-request processes, each with a goal of `generations` generations,
/// all accepted by a server of two workers (two running, two queued) under 10 % loss.
struct Burst {
  explicit Burst(int generations)
      : loss(10),
        server(std::make_unique<testing::ServerProcess>(
            158, std::vector<std::string>{"--workers", "2"})) {
    {
      Client probe(158);
      EXPECT_TRUE(probe.wait_for_server(20s)) << server->log();
    }
    for (int i = 0; i < 4; ++i) {
      requests.push_back(std::make_unique<testing::ServerProcess>(
          158,
          std::vector<std::string>{"--object", "torus", "--points", "300", "--population", "20",
                                   "--generations", std::to_string(generations), "--seed",
                                   std::to_string(i + 1), "--server-timeout", "20", "-q"},
          GRASPGA_REQUEST_BIN));
    }
    EXPECT_TRUE(accepted_in_log(*server, 4, 30s)) << server->log();
  }
  PacketLoss loss;
  std::unique_ptr<testing::ServerProcess> server;
  std::vector<std::unique_ptr<testing::ServerProcess>> requests;
};

// Both cases in one test: they share the domain, and ctest runs tests in parallel.
TEST(PacketLossRestartTest, AServerKilledOrRestartedInABurstEndsEveryRequestClearly) {
  {
    SCOPED_TRACE("killed");
    Burst burst(1000000);
    burst.server->signal(SIGKILL);
    burst.server->wait(5s);
    const auto killed = std::chrono::steady_clock::now();
    for (auto& request : burst.requests) {
      EXPECT_EQ(request->wait(40s), 3) << request->log();
      EXPECT_THAT(request->log(), HasSubstr("graspga-request: lost the graspga server (action "
                                            "graspga/plan_grasps, domain 158): it stopped or is "
                                            "unreachable, and no server came back within 20 s"));
    }
    // The lease (3 s), the grace for a server to come back (--server-timeout 20), the client's
    // 100 ms check, and a margin for a loaded machine.
    EXPECT_LT(std::chrono::steady_clock::now() - killed, 3s + 20s + 3s);
  }
  SCOPED_TRACE("restarted");
  Burst burst(4000);
  burst.server->signal(SIGKILL);
  burst.server->wait(5s);
  burst.server = std::make_unique<testing::ServerProcess>(158);  // restarted at once
  // A client that has matched the restarted server when the lease of the killed one runs out
  // sends its goal there and finishes (0); one whose discovery of it is still being repaired
  // by then reports the lost server, or no answer to its goal within --server-timeout (3).
  // Nothing waits on.
  int moved = 0, lost = 0;
  for (auto& request : burst.requests) {
    const int code = request->wait(40s);
    if (code == 3) {
      EXPECT_THAT(request->log(),
                  ::testing::AnyOf(HasSubstr("graspga-request: lost the graspga server"),
                                   HasSubstr("graspga-request: the server did not answer the "
                                             "goal within 20.0 s")));
    } else {
      EXPECT_EQ(code, 0) << request->log();
    }
    moved += code == 0;
    lost += code == 3;
  }
  EXPECT_EQ(moved + lost, 4);
  std::printf(
      "restart under 10 %% loss: %d requests finished on the restarted server, %d lost it\n", moved,
      lost);
}

}  // namespace
}  // namespace graspga
