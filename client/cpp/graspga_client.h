#pragma once
/// @file
/// C++ client of the graspga/plan_grasps DDS action: submit goals, stream their feedback,
/// cancel them and wait for their results. Delivery follows the fleet's rules
/// (protocol/delivery_machine.h): a goal is written once its server's reader has matched, sent
/// again until answered, moved with a new epoch when its server is lost, and ended once, by its
/// current epoch's result or by its result timeout. Every wait is bounded.

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "protocol/action_topics.h"
#include "protocol/goal_conversion.h"

namespace graspga::client {

using dds::Uuid;
using Feedback = ::graspga_interfaces::action::dds_::PlanGrasps_Feedback_;
using Goal = ::graspga_interfaces::action::dds_::PlanGrasps_Goal_;
using ResultMessage = ::graspga_interfaces::action::dds_::PlanGrasps_ResultMessage_;

/// The server went away while a client waited for it.
class ServerLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A goal's result did not come within its result timeout (Client::submit); its server was
/// asked to cancel it.
class ResultTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The result timeout a goal gets unless its submitter says otherwise: its time limit plus a
/// minute when it has one, else an hour.
double default_result_timeout_s(const ::graspga_interfaces::action::dds_::PlanGrasps_Goal_& goal);

/// Where a goal stands, from the client's point of view.
enum class Acceptance { kPending, kAccepted, kRejected };

/// A goal moved from a lost server to another (the goal runs again there from the start, with
/// the same seed, so to the same grasps).
struct Failover {
  Uuid from{};                ///< The server that was lost (or left).
  Uuid to{};                  ///< The server the goal was sent to.
  double lost_after_s = 0.0;  ///< Seconds from submission until the loss was noticed.
};

/// Outcome of a cancel request (ROS 2 action_msgs/CancelGoal return codes).
struct CancelOutcome {
  std::int8_t return_code = -1;  ///< -1: no reply within the timeout.
  std::vector<Uuid> goals_canceling;
};

class Client;

/// One submitted (or attached) goal. Obtained from Client::submit() or Client::attach(); stays
/// valid while its Client lives.
class GoalHandle {
 public:
  const Uuid& id() const { return id_; }

  /// Waits until the server accepts or rejects the goal (or the timeout passes). The client
  /// sends the goal again, with the same id, while no answer comes.
  /// @throws ServerLost if no server has been left for the server grace while waiting;
  ///         ResultTimeout once the goal's result timeout has passed.
  Acceptance wait_accepted(std::chrono::milliseconds timeout);
  /// The server's reason when rejected, else empty.
  std::string rejection_reason() const;

  /// The next feedback in arrival order, or nothing within the timeout. Feedback that arrived
  /// before the acceptance event is kept. After the result, returns what is left, then nothing.
  /// @throws ServerLost if the server disappears while waiting.
  std::optional<Feedback> next_feedback(std::chrono::milliseconds timeout);

  /// Calls `callback` on a client thread for each feedback from now on (queued feedback first).
  /// Replaces the pull form for this goal.
  void on_feedback(std::function<void(const Feedback&)> callback);

  /// Waits for the result (status SUCCEEDED, CANCELED or ABORTED with what was found): the
  /// result of the goal's current epoch, once (a server that lost the goal is not heard).
  /// @throws ServerLost if no server has been left for the server grace before the result
  ///         arrives; ResultTimeout once the goal's result timeout has passed.
  std::optional<ResultMessage> wait_result(std::chrono::milliseconds timeout);

  /// True once the goal's result timeout passed with no result.
  bool timed_out() const;

  /// The last status code seen on the status topic for this goal (ROS 2 codes; 0 unknown).
  std::int8_t status() const;

  /// The server that accepted the goal (zero until it is accepted).
  Uuid server_id() const;

  /// Every time the goal moved to another server because its server was lost or left, in order.
  std::vector<Failover> failovers() const;

  /// The epoch the goal is at (1 until it moves; docs/dds-contract.md, "Delivery").
  std::uint32_t epoch() const;

  /// Asks the server to cancel this goal and waits for its reply. A cancel asked for before the
  /// acceptance is known is sent once it is (waiting up to half the timeout for it); a rejected
  /// goal gives ERROR_REJECTED without asking; an unknown one ERROR_UNKNOWN_GOAL_ID.
  CancelOutcome cancel(std::chrono::milliseconds timeout);

  struct State;  ///< Shared with the client's listeners.

 private:
  friend class Client;
  GoalHandle(Client& client, Uuid id, std::shared_ptr<State> state)
      : client_(client), id_(id), state_(std::move(state)) {}
  Client& client_;
  Uuid id_;
  std::shared_ptr<State> state_;
};

/// A DDS participant talking to the graspga servers on one domain and action name.
class Client {
 public:
  /// `security_dir`, if not empty, turns on DDS-Security with that identity (docs/security.md).
  /// @throws dds::SecurityError if the security directory is bad, refused, or its permissions do
  ///         not allow a client's writers and readers; std::runtime_error if DDS entities cannot
  ///         be created; std::invalid_argument for a bad action name.
  Client(int domain, const std::string& action_name = dds::kDefaultActionName,
         const std::string& profile_file = "", const std::string& security_dir = "");
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// True once a server's endpoints are matched on every topic, within the timeout.
  bool wait_for_server(std::chrono::milliseconds timeout);

  /// True while a server is matched.
  bool server_available() const;

  /// What discovery has found so far (participants, matched endpoints, server states), for the
  /// message of a failed wait_for_server().
  std::string discovery_state() const;

  /// How long waits go on with no server at all (the last one lost or stopped) before they
  /// throw ServerLost: a stopped server that resumes, or a new one, takes the goals over within
  /// it. Default 10 s.
  void set_server_grace(std::chrono::milliseconds grace);

  /// Every live server's latest advertised state (id, host, workers, queue, running goals).
  std::vector<::graspga_interfaces::msg::dds_::ServerState_> servers() const;

  /// Submits the goal with a fresh goal id (or `goal_id` if given), naming the server with the
  /// most free capacity (or, if the goal names a server already, that one), once this client's
  /// goal writer has matched that server's goal reader; sends it again, with the same id, while
  /// no answer comes. If that server is lost or leaves before the result, the goal moves, with
  /// the same id at a new epoch, to another (docs/dds-contract.md, "Delivery"). `name_server`
  /// false sends it naming no server, as a client that knows of no fleet does: the servers then
  /// agree on one of them. `result_timeout_s`: how long the goal may take in all before it ends
  /// as timed out (its server is then asked to cancel it); none: default_result_timeout_s();
  /// 0: no limit. Returns at once.
  std::shared_ptr<GoalHandle> submit(Goal goal, std::optional<Uuid> goal_id = std::nullopt,
                                     bool name_server = true,
                                     std::optional<double> result_timeout_s = std::nullopt);

  /// A handle on a goal submitted elsewhere (e.g. by an earlier process): its result, status and
  /// further feedback are tracked from now on.
  std::shared_ptr<GoalHandle> attach(const Uuid& goal_id);

  /// Goals whose state this client holds: those a handle still refers to, and those not yet
  /// ended. The state of an ended goal goes with its last handle.
  std::size_t tracked_goals() const;

  /// Cancels every goal this client submitted.
  CancelOutcome cancel_all(std::chrono::milliseconds timeout);

  /// This client's id, sent with every goal (used to cancel "all of a client"): its DDS
  /// participant's GUID prefix, so the server can tell when it hears this client's readers.
  const Uuid& client_id() const { return client_id_; }

  class Impl;

 private:
  friend class GoalHandle;
  std::unique_ptr<Impl> impl_;
  Uuid client_id_{};
};

}  // namespace graspga::client
