// The fleet's rules (protocol/fleet_machine.h, protocol/delivery_machine.h) under the seeded
// simulation of tests/protocol/fleet_simulation.h: thousands of seeds of servers and clients
// with delayed, reordered and dropped messages, slow discovery, freezes longer than the lease,
// kills and restarts. Each seed must keep every invariant; a failing seed replays with
// `graspga-fleet-sim --seed N --trace`. Each rule switched off must let some seed break an
// invariant, so the simulation is shown to see what each rule is for.

#include "fleet_simulation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace graspga::sim {
namespace {

/// Seeds per shard; GRASPGA_SIM_SEEDS raises it for long runs.
std::uint64_t seeds_per_shard() {
  const char* env = std::getenv("GRASPGA_SIM_SEEDS");
  return env != nullptr && *env != '\0' ? std::strtoull(env, nullptr, 10) : 2500;
}

std::string describe(const SimReport& report) {
  std::string text = "seed " + std::to_string(report.seed) + " (" + report.scenario + "):";
  for (const auto& violation : report.violations) text += "\n  " + violation;
  return text + "\n  replay: graspga-fleet-sim --seed " + std::to_string(report.seed) + " --trace";
}

class FleetSimulationShard : public ::testing::TestWithParam<int> {};

TEST_P(FleetSimulationShard, EveryGoalEndsOnceWithItsResultAndNoServerFinishesAnotherCopy) {
  const std::uint64_t count = seeds_per_shard();
  const std::uint64_t first = 1 + static_cast<std::uint64_t>(GetParam()) * count;
  int failures = 0;
  long goals = 0, results = 0, failovers = 0, freezes = 0;
  for (std::uint64_t seed = first; seed < first + count; ++seed) {
    SimOptions options;
    options.seed = seed;
    const SimReport report = simulate(options);
    goals += report.goals;
    results += report.results;
    failovers += report.failovers;
    freezes += report.freezes;
    if (!report.violations.empty() && ++failures <= 5) ADD_FAILURE() << describe(report);
  }
  EXPECT_EQ(failures, 0);
  // The seeds do exercise what they claim to.
  EXPECT_GT(freezes, static_cast<long>(count) / 4);
  EXPECT_GT(failovers, static_cast<long>(count) / 10);
  EXPECT_GT(results, goals * 9 / 10);
  RecordProperty("goals", static_cast<int>(goals));
}

INSTANTIATE_TEST_SUITE_P(Seeds, FleetSimulationShard, ::testing::Range(0, 4));

TEST(FleetSimulation, ASeedReplaysExactly) {
  SimOptions options;
  options.seed = 4242;
  options.trace = true;
  const SimReport first = simulate(options);
  const SimReport second = simulate(options);
  EXPECT_EQ(first.trace, second.trace);
  EXPECT_FALSE(first.trace.empty());
}

/// The first seed (from 1) whose run breaks an invariant with these rules, or 0.
std::uint64_t first_failing_seed(const SimOptions& base, std::uint64_t limit,
                                 const std::string& violation) {
  for (std::uint64_t seed = 1; seed <= limit; ++seed) {
    SimOptions options = base;
    options.seed = seed;
    for (const auto& found : simulate(options).violations)
      if (found.find(violation) != std::string::npos) return seed;
  }
  return 0;
}

// The freeze the issue tried by hand, found by the simulation before its fix and pinned: seed 68
// stops a server for 9.6 s while it runs a goal; its client moves the goal to another server,
// which finishes it; the stopped one resumes and, without fencing and the hold after a stall,
// publishes its result too. With them, it gives the goal up.
constexpr std::uint64_t kFreezeSeed = 68;

TEST(FleetSimulation, PinnedAFrozenServerAndItsSuccessorBothFinishAGoalWithoutFencing) {
  SimOptions unfenced;
  unfenced.seed = kFreezeSeed;
  unfenced.server_rules.fencing = false;
  unfenced.server_rules.hold_after_stall = false;
  const SimReport broken = simulate(unfenced);
  EXPECT_THAT(broken.scenario, ::testing::HasSubstr("freeze a server 9.61"));
  EXPECT_THAT(broken.violations,
              ::testing::Contains(::testing::HasSubstr("two servers published a result")));
  SimOptions fenced;
  fenced.seed = kFreezeSeed;
  EXPECT_THAT(simulate(fenced).violations, ::testing::IsEmpty());
}

TEST(FleetSimulation, WithoutFencingSomeSeedRunsAGoalToTheEndOnTwoServers) {
  SimOptions unfenced;
  unfenced.server_rules.fencing = false;
  unfenced.server_rules.hold_after_stall = false;
  const std::uint64_t seed = first_failing_seed(unfenced, 2000, "two servers published");
  ASSERT_NE(seed, 0u) << "the simulation did not find the double finish after a freeze";
  SimOptions fenced;
  fenced.seed = seed;
  EXPECT_THAT(simulate(fenced).violations, ::testing::IsEmpty()) << "seed " << seed;
}

TEST(FleetSimulation, WithoutResendsAGoalWrittenBeforeItsReaderMatchedIsLost) {
  SimOptions no_resend;
  no_resend.client_rules.resend = false;
  EXPECT_NE(first_failing_seed(no_resend, 2000, "timed out"), 0u);
}

TEST(FleetSimulation, WithoutTheClaimTimeoutAnUnnamedGoalHeldByTheWrongServerIsLost) {
  SimOptions no_claim;
  no_claim.server_rules.claim_timeout = false;
  EXPECT_NE(first_failing_seed(no_claim, 3000, "timed out"), 0u);
}

TEST(FleetSimulation, WithoutResultFencingAClientTakesAFencedServersResult) {
  SimOptions stale;
  stale.server_rules.fencing = false;
  stale.server_rules.hold_after_stall = false;
  const std::string taken_stale = "took the result of a server it had moved it from";
  SimOptions careless = stale;
  careless.client_rules.fence_results = false;
  const std::uint64_t seed = first_failing_seed(careless, 3000, taken_stale);
  ASSERT_NE(seed, 0u);
  stale.seed = seed;
  for (const auto& violation : simulate(stale).violations)
    EXPECT_THAT(violation, ::testing::Not(::testing::HasSubstr(taken_stale)));
}

}  // namespace
}  // namespace graspga::sim
