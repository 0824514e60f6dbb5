#pragma once
/// @file
/// One server's share of the fleet's rules (docs/dds-contract.md, "Many servers", "Delivery"),
/// as a pure state machine of events and time: which goals it holds and at which epoch, which it
/// holds for another server (goals naming no server), when it takes one over, when it must give
/// one up (fencing), and what it does after a stall of its own. It never touches DDS, threads or
/// clocks: the server feeds it what arrived and the time, and carries out what it returns; the
/// fleet simulation (tests/protocol/fleet_simulation_test.cc) runs many of them under faults.
///
/// Times are seconds: `now` on a monotonic clock that keeps running while the process is stopped
/// (a freeze shows as a jump), `wall` on the wall clock that stamps the samples.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "protocol/fleet_rules.h"

namespace graspga::dds {

/// The fleet's timing, the same on every server.
struct FleetTiming {
  double lease_s = 3.0;         ///< DDS lease: a stopped peer is given up after this.
  double state_period_s = 1.0;  ///< Every server republishes its state at least this often.
  /// A new server takes goals that name no server from this long after it starts.
  double unnamed_settle_s = 1.0;
  /// How long the owner of a goal that names no server has to list it before the next server in
  /// rendezvous order takes it (settle + one state period).
  double claim_s = 2.0;
  /// A control loop that did not run for longer than this stalled (a freeze, a starved process):
  /// its peers may have given it up.
  double stall_s = 1.5;
  /// After a stall, how long a goal that names a server waits for its client to confirm it
  /// before the server gives it up; a goal naming no server is kept unless fenced by then.
  double confirm_s = 5.0;
  /// How long given-up goals, and goals taken after a move, are remembered.
  double memory_s = 600.0;
  /// How long a server lists the goals naming no server it ended.
  double ended_memory_s = 30.0;
  /// At most this many goals are listed as recent in the state (the oldest go first).
  std::size_t max_recent = 256;
};

/// A goal sample as the rules see it.
struct GoalArrival {
  Uuid goal{};
  Uuid client{};
  Uuid named{};                   ///< The server it names; zero: none.
  std::uint32_t epoch = 1;        ///< 0 on the wire counts as 1.
  std::uint64_t fingerprint = 0;  ///< Of its content, server and epoch left out.
  double written = 0.0;           ///< Wall seconds: its writer's source timestamp.
};

/// What to do with an arrived goal.
struct GoalDecision {
  enum Kind {
    kAccept,        ///< A new goal: validate it; run it at `epoch` (forget() if it is refused).
    kAnswerAgain,   ///< A goal held here: answer its acceptance (and result, if ended) again at
                    ///< `epoch`; `adopted` when the sample raised the epoch.
    kRejectReused,  ///< Another goal holds the id: refuse this one, `reason`.
    kShadow,        ///< Names no server and another server takes it: keep it, say nothing.
    kDefer,         ///< Names no server and arrived before this server settles: ask again later.
    kIgnore,        ///< For another server, or an older epoch of a goal given up here.
  };
  Kind kind = kIgnore;
  std::uint32_t epoch = 0;
  bool adopted = false;
  /// kAnswerAgain: its work ended while held after a stall, and the new epoch confirms it:
  /// publish the held result now.
  bool release = false;
  std::string reason;
};

/// Something the server must do, from a peer's state, a loss or the passing of time.
struct FleetAction {
  enum Kind {
    kWithdraw,       ///< Stop the goal and drop it without a result: `reason`.
    kTakeOver,       ///< Accept the shadowed goal at `epoch` (its owner is lost or silent).
    kRelease,        ///< Publish the goal's held result at `epoch`.
    kForgetShadow,   ///< Its holder finished it: drop the kept sample.
    kRetryDeferred,  ///< The settle time passed: decide the deferred goals again.
    kStalled,        ///< This server stalled for `seconds`: its state's incarnation changed.
  };
  explicit FleetAction(Kind kind = kWithdraw, const Uuid& goal = {}, std::uint32_t epoch = 0,
                       std::string reason = {})
      : kind(kind), goal(goal), epoch(epoch), reason(std::move(reason)) {}
  Kind kind = kWithdraw;
  Uuid goal{};
  std::uint32_t epoch = 0;
  std::string reason;
  double seconds = 0.0;
};

/// What to do with a goal's result when its work ends.
struct ResultDecision {
  bool publish = false;  ///< false: held until a kRelease (or dropped by a kWithdraw).
  std::uint32_t epoch = 0;
};

/// Switches for the rules the simulation shows to be needed: each off reproduces a fault.
struct FleetRuleSwitches {
  bool fencing = true;           ///< Give up a goal listed elsewhere at a higher epoch.
  bool hold_after_stall = true;  ///< After a stall, hold results until confirmed.
  bool claim_timeout = true;     ///< Take an unnamed goal its owner does not list in time.
};

class FleetMachine {
 public:
  FleetMachine(const Uuid& self, FleetTiming timing, double now, double wall,
               FleetRuleSwitches switches = {});

  const Uuid& self() const { return self_; }
  std::uint32_t incarnation() const { return incarnation_; }
  double unnamed_since() const { return unnamed_since_; }
  const FleetTiming& timing() const { return timing_; }

  /// Stops taking goals (shutting down): the state says not accepting.
  void stop_accepting() { accepting_ = false; }
  bool accepting() const { return accepting_; }

  // --- events -----------------------------------------------------------------------------

  GoalDecision on_goal(const GoalArrival& goal, double now, double wall);
  /// A peer's state (never this server's own).
  std::vector<FleetAction> on_peer_state(const ServerView& peer, double now);
  /// A peer's participant was lost or it left.
  std::vector<FleetAction> on_peer_lost(const Uuid& peer, double now);
  /// The passing of time: call at least every few hundred milliseconds.
  std::vector<FleetAction> on_tick(double now, double wall);
  /// A held goal's work ended (succeeded, canceled, aborted): publish its result now or hold it.
  ResultDecision on_finished(const Uuid& goal, double now);
  /// A goal accepted by kAccept or kTakeOver was refused after all (bad content, full queue).
  void forget(const Uuid& goal);
  /// A goal given up by the server itself (handed over on shutdown): like a withdrawal.
  void give_up(const Uuid& goal, double now);
  /// An ended goal's result expired: it is no longer held.
  void expire(const Uuid& goal);

  // --- queries ----------------------------------------------------------------------------

  /// The view of this server for its own state and for rendezvous: accepting, unnamed_since,
  /// incarnation, every unfinished goal as running (the server splits running and queued), and
  /// the recent list.
  ServerView own_view() const;
  /// Every server this one knows of, itself included.
  std::vector<ServerView> fleet() const;
  /// The unfinished goals held here, with their epochs.
  std::vector<GoalClaim> claims() const;
  /// The goals taken after a move, and the goals naming no server ended here, newest last, at
  /// most max_recent.
  std::vector<GoalClaim> recent() const;
  /// True if the goal is held here (unfinished, or ended with its result still kept).
  bool holds(const Uuid& goal) const { return held_.count(goal) != 0; }
  /// The epoch the goal is held at here; 0 if not held.
  std::uint32_t epoch_of(const Uuid& goal) const;
  /// True if another server holds the goal or held it: it, not this one, answers about it.
  bool held_elsewhere(const Uuid& goal) const;
  /// True if the goal is kept here for another server.
  bool shadows(const Uuid& goal) const { return shadows_.count(goal) != 0; }
  /// True if this server is the one that answers for a goal no server holds: the lowest id of
  /// the live servers.
  bool default_replier() const;
  /// True while results are held after a stall.
  bool suspect(const Uuid& goal) const;
  std::size_t shadow_count() const { return shadows_.size(); }

 private:
  struct Held {
    Uuid client{};
    std::uint64_t fingerprint = 0;
    std::uint32_t epoch = 1;
    bool unnamed = false;
    bool ended = false;    ///< Its result was published.
    bool suspect = false;  ///< Held after a stall: its result waits for a confirmation.
    double suspect_until = 0.0;
    bool result_held = false;  ///< Its work ended while suspect.
  };
  struct Shadow {
    Uuid client{};
    std::uint64_t fingerprint = 0;
    double written = 0.0;
    std::uint32_t epoch = 1;
    Uuid owner{};                 ///< The server expected to hold it.
    bool listed = false;          ///< The owner's state lists it.
    double owner_deadline = 0.0;  ///< When an unlisted owner is passed over.
    std::set<Uuid> passed_over;
  };
  struct Peer {
    ServerView view;
    double seen = 0.0;
  };

  void stall(double now, double seconds, std::vector<FleetAction>& actions);
  void withdraw(const Uuid& goal, std::uint32_t fenced_at, const std::string& why, double now,
                std::vector<FleetAction>& actions);
  void apply_loss(const Uuid& peer, double now, std::vector<FleetAction>& actions);
  /// Chooses the shadow's next owner (skipping lost and passed-over servers); takes it if that
  /// is this server.
  void advance_shadow(const Uuid& goal, Shadow& shadow, double now,
                      std::vector<FleetAction>& actions, bool& taken_here);
  void take_over(const Uuid& goal, const Shadow& shadow, double now,
                 std::vector<FleetAction>& actions);
  void note_recent(const Uuid& goal, std::uint32_t epoch, double now, double keep_s);

  Uuid self_;
  FleetTiming timing_;
  FleetRuleSwitches switches_;
  bool accepting_ = true;
  double unnamed_since_;  ///< Wall.
  std::uint32_t incarnation_ = 0;
  double last_tick_;
  double resumed_at_ = -1e300;  ///< When the last stall ended.
  bool deferred_waiting_ = false;
  std::map<Uuid, Held> held_;
  std::map<Uuid, Shadow> shadows_;
  std::map<Uuid, Peer> peers_;
  std::map<Uuid, double> pending_losses_;  ///< Peer losses reported right after a stall.
  std::map<Uuid, std::pair<std::uint32_t, double>> fenced_;  ///< Given up: epoch, when.
  std::map<Uuid, double> elsewhere_;  ///< Goals named for, or finished by, another server.
  struct Recent {
    std::uint32_t epoch = 1;
    double since = 0.0;
    double until = 0.0;
  };
  std::map<Uuid, Recent> recent_;
};

}  // namespace graspga::dds
