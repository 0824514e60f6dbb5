#pragma once
/// @file
/// One client's share of the fleet's rules (docs/dds-contract.md, "Delivery"), as a pure state
/// machine of events and time: where each of its goals goes and at which epoch, when to send it
/// again (no answer yet, its server stopped listing it, its server stalled), when to move it to
/// another server (its server was lost), which result ends it (exactly once, never a fenced
/// server's), and when it has waited long enough. No DDS, threads or clocks: the client
/// (client/cpp) feeds it what arrived and the time and carries out what it returns; the fleet
/// simulation runs many of them against many servers under faults.
///
/// A goal that names a server (graspga's clients name one) is moved by its client: the client
/// alone raises its epoch, so epochs never collide. A goal that names none is moved by the
/// servers (fleet_machine.h); its client only delivers it and follows it.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "protocol/fleet_rules.h"

namespace graspga::dds {

/// The client's timing.
struct DeliveryTiming {
  double lease_s = 3.0;         ///< DDS lease: a stopped server is given up after this.
  double state_period_s = 1.0;  ///< Servers republish their state at least this often.
  double resend_s = 1.0;        ///< A goal with no answer is sent again after this, doubling.
  double resend_max_s = 4.0;    ///< ... up to this.
  /// An accepted goal whose server's states stop listing it, with no result, for this long is
  /// sent again at a new epoch (the server gave it up, or lost it).
  double unlisted_s = 3.0;
  /// The client itself did not run for longer than this: its view of the servers is stale.
  double stall_s = 1.5;
};

/// How a goal ended for its client.
enum class DeliveryEnd {
  kResult,        ///< Its result arrived (take it).
  kRejected,      ///< Its server refused it; the reason is in the event.
  kTimedOut,      ///< No result by its deadline.
  kCanceledLost,  ///< Its cancel was asked for, and its server was lost before answering (or
                  ///< no server had it yet).
};

/// Something the client must do.
struct DeliveryAction {
  enum Kind {
    kSend,      ///< Write the goal naming `server` (zero: none) at `epoch`.
    kCancel,    ///< Ask `server` to cancel the goal (its deadline passed).
    kEnd,       ///< The goal ended as `end` says.
    kFailover,  ///< The goal moved from `from` to `server` (after its server was lost).
  };
  explicit DeliveryAction(Kind kind = kSend, const Uuid& goal = {}, const Uuid& server = {},
                          std::uint32_t epoch = 1)
      : kind(kind), goal(goal), server(server), epoch(epoch) {}
  Kind kind = kSend;
  Uuid goal{};
  Uuid server{};
  Uuid from{};
  std::uint32_t epoch = 1;
  DeliveryEnd end = DeliveryEnd::kResult;
  double lost_after_s = 0.0;  ///< kFailover: from submission to the loss.
};

/// Switches for the rules the simulation shows to be needed.
struct DeliveryRuleSwitches {
  bool resend = true;            ///< Send again when no answer comes.
  bool fence_results = true;     ///< Take no result of an older epoch from another server.
  bool confirm_on_stall = true;  ///< Confirm goals to a server whose incarnation changed.
};

class DeliveryMachine {
 public:
  explicit DeliveryMachine(DeliveryTiming timing = {}, DeliveryRuleSwitches switches = {});

  /// A new goal. `named`: this client chooses its server and moves it (else the servers do);
  /// `server`, if not zero, the server it goes to first (it waits for that one). `deadline`:
  /// when it ends as kTimedOut (monotonic seconds; infinity for none).
  std::vector<DeliveryAction> submit(const Uuid& goal, bool named, double deadline, double now,
                                     double wall, const Uuid& server = {});
  /// A server's state (its first, or a new one).
  std::vector<DeliveryAction> on_server_state(const ServerView& server, double now, double wall);
  /// The servers whose goal reader this client's goal writer has matched now.
  std::vector<DeliveryAction> on_matched(const std::set<Uuid>& servers, double now, double wall);
  /// A server's participant was lost, or it left.
  std::vector<DeliveryAction> on_server_lost(const Uuid& server, double now, double wall);
  /// A goal event: `server` accepted (or rejected, with `reason`) the goal at `epoch`.
  std::vector<DeliveryAction> on_event(const Uuid& goal, const Uuid& server, std::uint32_t epoch,
                                       bool accepted, double now);
  /// A result from `server` at `epoch`: true if it ends the goal (take it), false if it is a
  /// fenced server's or the goal has ended already.
  bool on_result(const Uuid& goal, const Uuid& server, std::uint32_t epoch);
  /// The passing of time: call at least every few hundred milliseconds.
  std::vector<DeliveryAction> on_tick(double now, double wall);
  /// Its cancel was asked for: it is not moved again; if its server is lost, or it never
  /// reached one, it ends kCanceledLost.
  std::vector<DeliveryAction> note_cancel(const Uuid& goal);
  /// Stops following a goal (its handle is gone and it ended, or the client closes).
  void forget(const Uuid& goal);

  /// The server holding the goal now (the one its current epoch went to, or that accepted it);
  /// zero if none.
  Uuid server_of(const Uuid& goal) const;
  std::uint32_t epoch_of(const Uuid& goal) const;
  bool ended(const Uuid& goal) const;
  bool tracks(const Uuid& goal) const { return goals_.count(goal) != 0; }
  /// The servers this client knows, with their latest states.
  std::vector<ServerView> servers() const;
  /// True if a server's state is known and its goal reader matched.
  bool reachable(const Uuid& server) const;

 private:
  struct Goal {
    bool named = true;
    std::uint32_t epoch = 1;
    Uuid target{};          ///< Named: the server the current epoch goes to.
    bool pinned = false;    ///< Its submitter named `target`: wait for it even before its state.
    Uuid holder{};          ///< The server whose acceptance at the current epoch came.
    bool sent = false;      ///< The current epoch was written.
    bool accepted = false;  ///< ... and accepted.
    bool ended = false;
    bool cancel_requested = false;
    double submitted = 0.0;
    double sent_wall = 0.0;
    double next_resend = 0.0;
    double resend_interval = 0.0;
    double deadline = 0.0;
    double unlisted_since = -1.0;
    std::optional<Uuid> moving_from;  ///< Lost server the next send moves it away from.
    double lost_after_s = 0.0;
  };
  struct Server {
    ServerView view;
    bool has_state = false;
  };

  void try_send(const Uuid& id, Goal& goal, double now, double wall,
                std::vector<DeliveryAction>& actions);
  void send(const Uuid& id, Goal& goal, const Uuid& server, double now, double wall,
            std::vector<DeliveryAction>& actions);
  void move(Goal& goal, const Uuid& from, double now);
  /// A goal naming no server is held by `server` at `epoch` now.
  void taken_by(const Uuid& id, Goal& goal, const Uuid& server, std::uint32_t epoch, double now,
                std::vector<DeliveryAction>& actions);
  void apply_loss(const Uuid& server, double now, double wall,
                  std::vector<DeliveryAction>& actions);
  void end(const Uuid& id, Goal& goal, DeliveryEnd how, std::vector<DeliveryAction>& actions);
  std::vector<ServerView> reachable_views() const;
  std::map<Uuid, int> pending_by_server() const;

  DeliveryTiming timing_;
  DeliveryRuleSwitches switches_;
  std::map<Uuid, Goal> goals_;
  std::map<Uuid, Server> servers_;
  std::set<Uuid> matched_;  ///< Kept apart: a server's loss and return do not reset it.
  std::map<Uuid, double> pending_losses_;
  double last_tick_ = -1.0;
  double resumed_at_ = -1e300;
};

}  // namespace graspga::dds
