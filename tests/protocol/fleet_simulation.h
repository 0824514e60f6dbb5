#pragma once
/// @file
/// A deterministic simulation of a graspga fleet, in the spirit of FoundationDB's: N servers
/// (FleetMachine) and M clients (DeliveryMachine) on a simulated DDS, seeded, with delayed,
/// reordered and dropped messages, discovery that takes its time, freezes longer than the
/// lease, kills and restarts. The network follows the DDS behaviours that lost goals on the real
/// one: a volatile sample reaches only the readers matched when it was written; a reader that
/// has not discovered a writer yet gets its samples later; a writer that gives a reader up (its
/// lease ran out) drops what it had not delivered, and replays its transient-local history when
/// the two find each other again. Every run checks the fleet's promises (invariants below); a
/// failing seed replays exactly, with a trace.

#include <cstdint>
#include <string>
#include <vector>

#include "protocol/delivery_machine.h"
#include "protocol/fleet_machine.h"

namespace graspga::sim {

struct SimOptions {
  std::uint64_t seed = 1;
  dds::FleetRuleSwitches server_rules;
  dds::DeliveryRuleSwitches client_rules;
  bool trace = false;  ///< Keep a line per event in the report.
};

/// What one run did, and what it broke.
struct SimReport {
  std::uint64_t seed = 0;
  std::string scenario;                 ///< The servers, clients and faults of this seed.
  std::vector<std::string> violations;  ///< Empty: every invariant held.
  int goals = 0;
  int results = 0;        ///< Goals ended with a result.
  int rejected = 0;       ///< ... rejected (a full queue).
  int canceled_lost = 0;  ///< ... canceled while their server was lost.
  int timed_out = 0;
  int executions = 0;  ///< Goal starts on any server (a goal that moved starts again).
  int failovers = 0;
  /// Goals naming no server that two servers finished after a server fault (allowed: see
  /// simulate()).
  int unnamed_finished_twice = 0;
  int freezes = 0, kills = 0, restarts = 0;
  double simulated_s = 0.0;
  std::string trace;
};

/// Runs one seed. The invariants:
/// - a goal ends at most once for its client;
/// - the result a client takes is its goal's (succeeded, or canceled when it asked);
/// - no two servers publish a result for the same goal (but when the first died before its
///   client had the result, and, for a goal naming no server, when a server stalled, died or
///   lagged during the run: the servers then cannot tell a stopped holder from a dead one);
/// - no goal ends later than its deadline;
/// - every goal of a client that is still there ends, and (the run ending calm, with a server
///   up) ends with a result, not a timeout.
SimReport simulate(const SimOptions& options);

}  // namespace graspga::sim
