#pragma once
/// @file
/// The rules every participant of a fleet applies alike (docs/dds-contract.md, "Many servers"),
/// as pure functions of plain values: which server a client names for a goal, which server takes
/// a goal that names none, and what a server's advertised state says about a goal. No DDS here:
/// the server's and the client's state machines (fleet_machine.h, delivery_machine.h) and the
/// simulation that tests them use these, and the DDS adapters convert ServerState_ to a
/// ServerView.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "protocol/uuid.h"

namespace graspga::dds {

/// A goal a server holds, and the epoch it holds it at. Every move of a goal to another server
/// (a client's failover, a server's takeover) raises its epoch; a server that learns of a higher
/// epoch for a goal it runs stops running it.
struct GoalClaim {
  Uuid goal{};
  std::uint32_t epoch = 1;
  bool operator==(const GoalClaim& other) const {
    return goal == other.goal && epoch == other.epoch;
  }
};

/// A server as the fleet's rules see it: what its latest ServerState_ says.
struct ServerView {
  Uuid id{};
  bool accepting = true;
  int workers = 1;
  int max_queued = 0;
  /// Wall-clock seconds from which it takes goals that name no server.
  double unnamed_since = 0.0;
  /// Raised each time the server resumes from a stall (a freeze, say) long enough for its
  /// peers to have given it up: its clients then confirm their goals to it again.
  std::uint32_t incarnation = 0;
  std::vector<GoalClaim> running;
  std::vector<GoalClaim> queued;
  /// Goals whose whereabouts others must learn even once they end: those it accepted after a
  /// move (epoch 2 and above), finished or not, for a long while (so a server that stalled
  /// learns that its goal went elsewhere), and those naming no server that it ended, for a short
  /// while (so a server that holds one for it, having received it late, does not take it over).
  std::vector<GoalClaim> recent;
};

/// Goals a server can take now without waiting: workers + max_queued - running - queued.
int free_capacity(const ServerView& server);

/// The epoch at which `server` lists `goal` as running or queued; 0 if it does not.
std::uint32_t active_epoch(const ServerView& server, const Uuid& goal);

/// The epoch at which `server` lists `goal` in its recent list; 0 if it does not.
std::uint32_t recent_epoch(const ServerView& server, const Uuid& goal);

/// A deterministic 64-bit score of (goal, server): every participant computes the same.
std::uint64_t rendezvous_score(const Uuid& goal_id, const Uuid& server_id);

/// The server a client names for its next goal: the accepting server with the most free worker
/// slots (workers - running - queued - `pending`: goals this client sent it that its state does
/// not list yet), then the most free capacity, then the highest rendezvous score of `goal_id` (so
/// concurrent clients spread instead of herding). Nothing if none accepts.
std::optional<Uuid> pick_server(const std::vector<ServerView>& servers,
                                const std::map<Uuid, int>& pending, const Uuid& goal_id);

/// The servers that may take a goal naming no server, written at `written` (wall seconds), in
/// the order they take it: the accepting servers whose unnamed_since is at or before `written`
/// (if none is, every accepting server), by descending rendezvous score. The first is the
/// goal's owner; if it does not list the goal in time, or is lost, the next takes it.
std::vector<Uuid> unnamed_goal_order(const std::vector<ServerView>& servers, const Uuid& goal_id,
                                     double written);

/// The first of unnamed_goal_order(); nothing if no server accepts.
std::optional<Uuid> unnamed_goal_owner(const std::vector<ServerView>& servers, const Uuid& goal_id,
                                       double written);

}  // namespace graspga::dds
