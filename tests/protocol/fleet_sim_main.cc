// graspga-fleet-sim: runs the fleet simulation (tests/protocol/fleet_simulation.h) for a range
// of seeds and prints what each broke, or one seed's whole trace. The long form of the
// simulation test: `graspga-fleet-sim --seeds 1000000` (CI runs 10,000 in fleet_simulation).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fleet_simulation.h"

namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "graspga-fleet-sim: %s\n", why);
  std::fprintf(stderr,
               "usage: graspga-fleet-sim [--seed N [--trace]] [--from N --seeds COUNT] "
               "[--no-fencing] [--no-hold] [--no-claim] [--no-resend] [--no-result-fencing]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  graspga::sim::SimOptions base;
  std::uint64_t from = 1, count = 1000;
  bool one = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::uint64_t {
      if (i + 1 >= argc) std::exit(usage(("missing value after " + arg).c_str()));
      char* end = nullptr;
      const std::uint64_t v = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0') std::exit(usage(("not a number after " + arg).c_str()));
      return v;
    };
    if (arg == "--seed") {
      from = value();
      count = 1;
      one = true;
    } else if (arg == "--from") {
      from = value();
    } else if (arg == "--seeds") {
      count = value();
    } else if (arg == "--trace") {
      base.trace = true;
    } else if (arg == "--no-fencing") {
      base.server_rules.fencing = false;
    } else if (arg == "--no-hold") {
      base.server_rules.hold_after_stall = false;
    } else if (arg == "--no-claim") {
      base.server_rules.claim_timeout = false;
    } else if (arg == "--no-resend") {
      base.client_rules.resend = false;
    } else if (arg == "--no-result-fencing") {
      base.client_rules.fence_results = false;
    } else {
      return usage(("unknown option " + arg).c_str());
    }
  }
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t failing = 0;
  long goals = 0, results = 0, timeouts = 0, executions = 0, failovers = 0, freezes = 0, kills = 0;
  for (std::uint64_t seed = from; seed < from + count; ++seed) {
    graspga::sim::SimOptions options = base;
    options.seed = seed;
    const auto report = graspga::sim::simulate(options);
    goals += report.goals;
    results += report.results;
    timeouts += report.timed_out;
    executions += report.executions;
    failovers += report.failovers;
    freezes += report.freezes;
    kills += report.kills + report.restarts;
    if (one) {
      std::printf("%s", report.trace.c_str());
      std::printf("seed %llu: %s\n", static_cast<unsigned long long>(seed),
                  report.scenario.c_str());
    }
    if (!report.violations.empty()) {
      ++failing;
      std::printf("seed %llu FAILED (%s)\n", static_cast<unsigned long long>(seed),
                  report.scenario.c_str());
      for (const auto& v : report.violations) std::printf("  %s\n", v.c_str());
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%llu seeds in %.1f s: %llu failing; %ld goals, %ld results, %ld timed out, %.3f "
      "executions per goal, %ld failovers, %ld freezes, %ld kills and restarts\n",
      static_cast<unsigned long long>(count), seconds, static_cast<unsigned long long>(failing),
      goals, results, timeouts, goals ? static_cast<double>(executions) / goals : 0.0, failovers,
      freezes, kills);
  return failing == 0 ? 0 : 1;
}
