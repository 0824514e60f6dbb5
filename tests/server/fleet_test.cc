// Several graspga-server processes on one domain and action: every goal is accepted and run by
// exactly one of them, work spreads, a killed or stopped server's goals finish on another with
// the grasps graspga-offline finds, and a goal whose client is gone is canceled after the grace.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <thread>

#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/search.h"
#include "graspga_client.h"
#include "io/object_source.h"
#include "observer.h"
#include "server_process.h"
#include "test_goals.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using client::Acceptance;
using client::Client;
using dds::Uuid;
using ::testing::HasSubstr;
using ::testing::Not;

using testing::goal_for;
using testing::object;

using testing::small_search;

/// Servers with one worker each, as the fleet figures are taken.
std::vector<std::unique_ptr<testing::ServerProcess>> start_servers(
    int domain, int count, std::vector<std::string> extra = {}) {
  std::vector<std::unique_ptr<testing::ServerProcess>> servers;
  std::vector<std::string> args{"--workers", "1"};
  args.insert(args.end(), extra.begin(), extra.end());
  for (int i = 0; i < count; ++i)
    servers.push_back(std::make_unique<testing::ServerProcess>(domain, args));
  return servers;
}

/// Waits until the client sees `count` live servers.
bool wait_for_servers(const Client& client, std::size_t count,
                      std::chrono::milliseconds timeout = 15s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (client.servers().size() == count) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

/// Waits until every server the client sees takes goals that name no server without deferring
/// them (its unnamed_since has passed).
void wait_settled(const Client& client) {
  for (const auto& server : client.servers()) {
    const double wait_s =
        dds::seconds_of(server.unnamed_since()) - dds::seconds_of(dds::now_stamp());
    if (wait_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait_s + 0.05));
  }
}

/// Waits until every server's log says it knows the other `count - 1`.
void wait_joined(const std::vector<std::unique_ptr<testing::ServerProcess>>& servers) {
  const std::string line = "joined (" + std::to_string(servers.size()) + " servers)";
  const auto deadline = std::chrono::steady_clock::now() + 15s;
  for (const auto& server : servers) {
    while (server->log().find(line) == std::string::npos &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(20ms);
  }
}

/// How often each server's log says it executed `goal`.
std::vector<int> executions(const std::vector<std::unique_ptr<testing::ServerProcess>>& servers,
                            const Uuid& goal) {
  std::vector<int> counts;
  const std::string line = "goal " + dds::to_string(goal) + " executing";
  for (const auto& server : servers) {
    const std::string log = server->log();
    int n = 0;
    for (auto at = log.find(line); at != std::string::npos; at = log.find(line, at + 1)) ++n;
    counts.push_back(n);
  }
  return counts;
}

int total(const std::vector<int>& counts) {
  int sum = 0;
  for (int c : counts) sum += c;
  return sum;
}

/// Counts the acceptances and results the observer sees for each goal.
struct Tally {
  std::map<Uuid, int> accepted;
  std::map<Uuid, int> results;
};

Tally drain(client::Observer& observer, std::chrono::milliseconds quiet = 500ms) {
  Tally tally;
  while (auto event = observer.next(quiet)) {
    if (auto* e = std::get_if<client::ObservedEvent::Event>(&event->message)) {
      if (e->accepted()) ++tally.accepted[e->goal_id().uuid()];
    } else if (auto* r = std::get_if<client::ResultMessage>(&event->message)) {
      ++tally.results[r->goal_id().uuid()];
    }
  }
  return tally;
}

/// The grasps graspga-offline finds for the goal, compared bit for bit with a result.
void expect_offline_grasps(const LoadedObject& o, const PlanParameters& parameters,
                           const client::ResultMessage& result) {
  const GraspProblem problem(o.points, parameters.contact_model);
  const auto evaluator = make_evaluator(problem, EvaluatorKind::kFast);
  Random rng(parameters.search.seed);
  SearchParameters one_thread = parameters.search;
  one_thread.threads = 1;
  const SearchResult offline = run_search(*evaluator, problem.size(), one_thread, rng);
  const auto expected = best_grasp_records(offline.archive, problem.points(),
                                           static_cast<std::size_t>(parameters.top_k));
  const auto& got = result.result().grasps();
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const GraspRecord record = dds::from_wire_grasp(got[i]);
    EXPECT_EQ(record.indices, expected[i].indices) << "grasp " << i;
    EXPECT_EQ(record.epsilon, expected[i].epsilon) << "grasp " << i;
  }
  EXPECT_EQ(result.result().evaluations(), offline.evaluations);
}

TEST(FleetTest, ThirtyGoalsOfThreeClientsRunOnceEachAndOnEveryServer) {
  const int domain = 130;
  auto servers = start_servers(domain, 3);
  client::Observer observer(domain);
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < 3; ++i) {
    clients.push_back(std::make_unique<Client>(domain));
    ASSERT_TRUE(clients.back()->wait_for_server(15s));
    ASSERT_TRUE(wait_for_servers(*clients.back(), 3));
  }
  const LoadedObject torus = object("torus", 300, 3);
  std::vector<std::vector<std::shared_ptr<client::GoalHandle>>> handles(3);
  std::vector<std::thread> submitters;
  for (int c = 0; c < 3; ++c) {
    submitters.emplace_back([&, c] {
      for (int g = 0; g < 10; ++g) {
        handles[c].push_back(
            clients[c]->submit(goal_for(torus, small_search(100 + 10 * c + g, 30, 60))));
        std::this_thread::sleep_for(30ms);
      }
    });
  }
  for (auto& t : submitters) t.join();
  std::set<Uuid> ids;
  for (auto& client_handles : handles) {
    for (auto& handle : client_handles) {
      ASSERT_EQ(handle->wait_accepted(20s), Acceptance::kAccepted) << handle->rejection_reason();
      const auto result = handle->wait_result(60s);
      ASSERT_TRUE(result.has_value());
      EXPECT_EQ(result->status(), dds::kStatusSucceeded) << result->result().message();
      ids.insert(handle->id());
    }
  }
  ASSERT_EQ(ids.size(), 30u);
  std::vector<int> per_server(3, 0);
  for (const Uuid& id : ids) {
    const auto counts = executions(servers, id);
    EXPECT_EQ(total(counts), 1) << dds::to_string(id);
    for (int s = 0; s < 3; ++s) per_server[s] += counts[s];
  }
  for (int s = 0; s < 3; ++s) EXPECT_GT(per_server[s], 0) << "server " << s << " ran none";
  const Tally tally = drain(observer);
  for (const Uuid& id : ids) {
    EXPECT_EQ(tally.accepted.count(id) ? tally.accepted.at(id) : 0, 1) << dds::to_string(id);
    EXPECT_EQ(tally.results.count(id) ? tally.results.at(id) : 0, 1) << dds::to_string(id);
  }
}

TEST(FleetTest, GoalsThatNameNoServerRunOnceAndSpread) {
  const int domain = 131;
  auto servers = start_servers(domain, 3);
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(15s));
  ASSERT_TRUE(wait_for_servers(client, 3));
  wait_joined(servers);
  const LoadedObject torus = object("torus", 300, 4);
  std::vector<std::shared_ptr<client::GoalHandle>> handles;
  for (int g = 0; g < 12; ++g)
    handles.push_back(
        client.submit(goal_for(torus, small_search(200 + g, 30, 30)), std::nullopt, false));
  std::vector<int> per_server(3, 0);
  for (auto& handle : handles) {
    ASSERT_EQ(handle->wait_accepted(20s), Acceptance::kAccepted) << handle->rejection_reason();
    const auto result = handle->wait_result(60s);
    ASSERT_TRUE(result.has_value());
    EXPECT_EQ(result->status(), dds::kStatusSucceeded);
    const auto counts = executions(servers, handle->id());
    EXPECT_EQ(total(counts), 1) << dds::to_string(handle->id());
    for (int s = 0; s < 3; ++s) per_server[s] += counts[s];
  }
  EXPECT_GE(std::count_if(per_server.begin(), per_server.end(), [](int n) { return n > 0; }), 2);
}

// Servers started at the same moment discover each other while each is still being made: a
// discovery callback then reached a server's inbox before its mutex existed, and about one
// start in ten aborted ("terminate called after throwing std::system_error").
TEST(FleetTest, ServersStartedAtOnceAllServeAndStop) {
  const int domain = 138;
  for (int round = 0; round < 5; ++round) {
    auto servers = start_servers(domain, 3);
    for (auto& server : servers) EXPECT_TRUE(server->wait_log(" serving ", 10s)) << server->log();
    for (auto& server : servers) server->signal(SIGTERM);
    for (auto& server : servers) {
      EXPECT_EQ(server->wait(10s), 0) << server->log();
      EXPECT_THAT(server->log(), Not(HasSubstr("terminate called")));
    }
  }
}

TEST(FleetTest, AServerThatJoinsLateTakesNewWork) {
  const int domain = 132;
  auto servers = start_servers(domain, 1);
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(15s));
  ASSERT_TRUE(wait_for_servers(client, 1));
  const LoadedObject torus = object("torus", 300, 5);
  auto first = client.submit(goal_for(torus, small_search(300, 30, 30)));
  ASSERT_TRUE(first->wait_result(60s).has_value());
  servers.push_back(
      std::make_unique<testing::ServerProcess>(domain, std::vector<std::string>{"--workers", "1"}));
  ASSERT_TRUE(wait_for_servers(client, 2));
  std::vector<std::shared_ptr<client::GoalHandle>> handles;
  for (int g = 0; g < 4; ++g)
    handles.push_back(client.submit(goal_for(torus, small_search(301 + g, 30, 200))));
  for (auto& handle : handles) ASSERT_TRUE(handle->wait_result(60s).has_value());
  int late = 0;
  for (auto& handle : handles) late += executions(servers, handle->id())[1];
  EXPECT_GE(late, 1) << servers[1]->log();
}

/// Goals of about a second each on this machine.
constexpr int kPopulation = 100;
constexpr int kGenerations = 3000;

TEST(FleetTest, AKilledServersRunningAndQueuedGoalsSucceedElsewhereWithTheOfflineGrasps) {
  const int domain = 133;
  auto servers = start_servers(domain, 2);
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(15s));
  ASSERT_TRUE(wait_for_servers(client, 2));
  wait_settled(client);
  const LoadedObject torus = object("torus", 400, 6);
  struct Sent {
    PlanParameters parameters;
    std::shared_ptr<client::GoalHandle> handle;
  };
  std::vector<Sent> sent;
  for (int g = 0; g < 6; ++g) {
    const PlanParameters p = small_search(400 + g, kPopulation, kGenerations);
    // Two of them name no server: the servers, not the client, move those.
    sent.push_back({p, client.submit(goal_for(torus, p), std::nullopt, g < 4)});
  }
  for (auto& s : sent) ASSERT_EQ(s.handle->wait_accepted(20s), Acceptance::kAccepted);
  // The victim: the server of the first goal, once it runs it.
  const Uuid victim = sent[0].handle->server_id();
  const auto victim_state = [&] {
    for (const auto& state : client.servers())
      if (state.server_id().uuid() == victim) return state;
    return ::graspga_interfaces::msg::dds_::ServerState_{};
  };
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (victim_state().running().empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  std::size_t victim_index = 0;
  for (std::size_t i = 0; i < servers.size(); ++i) {
    if (servers[i]->log().find("as server " + dds::to_string(victim)) != std::string::npos)
      victim_index = i;
  }
  std::set<std::size_t> on_victim;
  for (std::size_t i = 0; i < sent.size(); ++i)
    if (sent[i].handle->server_id() == victim) on_victim.insert(i);
  servers[victim_index]->signal(SIGKILL);
  int moved = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const auto result = sent[i].handle->wait_result(90s);
    ASSERT_TRUE(result.has_value());
    EXPECT_EQ(result->status(), dds::kStatusSucceeded) << result->result().message();
    const auto failovers = sent[i].handle->failovers();
    if (result->server_id().uuid() == victim || !on_victim.count(i)) {
      // Finished before the kill, or never on the victim: it did not move.
      EXPECT_TRUE(failovers.empty())
          << "goal " << i << " on the victim: " << on_victim.count(i) << ", result from "
          << dds::to_string(result->server_id().uuid()) << ", moved from "
          << dds::to_string(failovers.front().from) << " to "
          << dds::to_string(failovers.front().to) << ", victim " << dds::to_string(victim);
    } else {
      ++moved;
      ASSERT_EQ(failovers.size(), 1u) << "goal " << i;
      EXPECT_EQ(failovers.front().from, victim);
      EXPECT_EQ(failovers.front().to, result->server_id().uuid());
    }
    expect_offline_grasps(torus, sent[i].parameters, *result);
  }
  EXPECT_GE(moved, 2) << "the victim should have held a running and a queued goal";
}

TEST(FleetTest, SigtermHandsRunningAndQueuedGoalsOver) {
  const int domain = 134;
  auto servers = start_servers(domain, 2);
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(15s));
  ASSERT_TRUE(wait_for_servers(client, 2));
  wait_joined(servers);
  const LoadedObject torus = object("torus", 400, 7);
  std::vector<std::shared_ptr<client::GoalHandle>> handles;
  for (int g = 0; g < 4; ++g)
    handles.push_back(
        client.submit(goal_for(torus, small_search(500 + g, kPopulation, kGenerations))));
  for (auto& h : handles) ASSERT_EQ(h->wait_accepted(20s), Acceptance::kAccepted);
  ASSERT_TRUE(handles[0]->next_feedback(20s).has_value());
  const Uuid leaving = handles[0]->server_id();
  std::size_t index =
      servers[0]->log().find("as server " + dds::to_string(leaving)) != std::string::npos ? 0 : 1;
  servers[index]->signal(SIGTERM);
  for (auto& h : handles) {
    const auto result = h->wait_result(90s);
    ASSERT_TRUE(result.has_value());
    EXPECT_EQ(result->status(), dds::kStatusSucceeded) << result->result().message();
  }
  EXPECT_EQ(servers[index]->wait(10s), 0);
  EXPECT_THAT(servers[index]->log(), HasSubstr("handing"));
  EXPECT_THAT(servers[index]->log(), HasSubstr("over to 1 other servers"));
}

/// graspga-request submits a goal that runs until it is canceled; once it runs, the request
/// process is killed. 10^6 generations (the most a goal may ask for) take minutes: 10^5 ended
/// in 8 s on an idle machine, before a test's cancel, which then found the goal terminated.
/// Feedback every 1000 generations: at one per generation (about 15,000 a second) the flood
/// to the test's readers delayed a cancel reply past its 5 s on a loaded machine.
std::string orphan_goal(int domain, client::Observer& observer) {
  // Population 1000: about 1,000 generations a second, so a goal canceled after ~10 s has a
  // result of ~0.5 MB. At population 40 it ran 2 x 10^5 generations, and its 12 MB result (a
  // row per generation) did not reach a client within 10 s on a loaded machine.
  testing::ServerProcess request(domain,
                                 {"--object", "torus", "--points", "300", "--population", "1000",
                                  "--generations", "1000000", "--feedback-every", "100", "--quiet"},
                                 GRASPGA_REQUEST_BIN);
  std::string goal;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (goal.empty() && std::chrono::steady_clock::now() < deadline) {
    if (auto event = observer.next(100ms)) {
      if (auto* status = std::get_if<client::ObservedEvent::Status>(&event->message)) {
        for (const auto& s : status->status_list())
          if (s.status() == dds::kStatusExecuting)
            goal = dds::to_string(s.goal_info().goal_id().uuid());
      }
    }
  }
  request.signal(SIGKILL);
  request.wait(5s);
  return goal;
}

TEST(FleetTest, AGoalWhoseClientIsGoneIsCanceledAfterTheGraceAndItsResultStaysReadable) {
  const int domain = 135;
  testing::ServerProcess server(domain, {"--orphan-grace", "1"});
  client::Observer observer(domain);
  const std::string goal = orphan_goal(domain, observer);
  ASSERT_FALSE(goal.empty()) << server.log();
  const auto killed = std::chrono::steady_clock::now();
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(15s));
  const auto handle = client.attach(dds::parse_uuid(goal));
  const auto result = handle->wait_result(30s);
  if (!result) {
    int seen = 0;
    while (auto event = observer.next(500ms))
      if (std::get_if<client::ResultMessage>(&event->message)) ++seen;
    ADD_FAILURE() << "no result for the attached goal; an observer saw " << seen << " results";
  }
  ASSERT_TRUE(result.has_value()) << server.log();
  EXPECT_EQ(result->status(), dds::kStatusCanceled);
  EXPECT_THAT(result->result().message(), HasSubstr("its client was gone for 1 s"));
  EXPECT_LT(std::chrono::steady_clock::now() - killed, 12s);  // lease 3 s + grace 1 s + margin
  EXPECT_THAT(server.log(), HasSubstr("is gone; canceling it in 1 s"));
}

TEST(FleetTest, WithGraceZeroAGoalWhoseClientIsGoneRunsOn) {
  const int domain = 136;
  testing::ServerProcess server(domain, {"--orphan-grace", "0"});
  client::Observer observer(domain);
  // The client that takes the orphan over is already running, as a robot's supervisor would be.
  // Made after the SIGKILL, a new participant matched the server only after more than 15 s, twice
  // in about a dozen CI runs (never in 15 runs here on a loaded machine); that stall is a
  // discovery question of its own, not what this test is about.
  Client client(domain);
  ASSERT_TRUE(client.wait_for_server(15s)) << server.log();
  const std::string goal = orphan_goal(domain, observer);
  ASSERT_FALSE(goal.empty()) << server.log();
  EXPECT_TRUE(server.wait_log("is gone", 10s)) << server.log();  // past the killed client's lease
  const auto handle = client.attach(dds::parse_uuid(goal));
  EXPECT_FALSE(handle->wait_result(3s).has_value());  // beyond the lease: still running
  EXPECT_EQ(handle->cancel(5s).return_code, dds::kCancelErrorNone) << server.log();
  const auto result = handle->wait_result(10s);
  ASSERT_TRUE(result.has_value()) << server.log();
  EXPECT_THAT(result->result().message(), HasSubstr("canceled on request"));
}

}  // namespace
}  // namespace graspga
