#pragma once
/// @file
/// The server's state and its control loop, shared by the files that implement it by concern:
/// grasp_server.cc (the loop, the inbox, the workers), grasp_server_fleet.cc (the fleet's
/// states and actions, clients found and lost), grasp_server_goals.cc (goals, cancels, results)
/// and grasp_server_ros.cc (the ROS 2 action protocol). Internal to graspga_dds_server.
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <variant>
#include <vector>

#include "protocol/fleet_machine.h"
#include "protocol/status.h"
#include "server/goal_book.h"
#include "server/goal_runner.h"
#include "server/grasp_server.h"
#include "server/keyed_endpoints.h"
#include "server/ros_endpoints.h"
#include "server/viz_publisher.h"

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using action_msgs::msg::dds_::GoalInfo_;
using action_msgs::msg::dds_::GoalStatus_;
using action_msgs::msg::dds_::GoalStatusArray_;
using GoalPtr = GoalBook::GoalPtr;

/// The participant name of graspga's clients (client/cpp): a server makes their own writers as
/// soon as it finds them.
inline constexpr const char* kClientParticipantName = "graspga_client";

inline double steady_now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
inline double wall_now() { return seconds_of(now_stamp()); }

inline std::string describe(const PlanRequest& request) {
  return request.object_name + ", " + std::to_string(request.points.size()) + " points" +
         (request.normals_given ? "" : " (normals to estimate)") + ", " +
         to_string(request.parameters.search.method) + " " +
         std::to_string(request.parameters.search.population) + " x " +
         std::to_string(request.parameters.search.generations);
}

inline std::string format_seconds(double seconds) {
  std::ostringstream text;
  text << seconds;
  return text.str();
}

inline Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// The fleet's timing for a server with these options (docs/dds-contract.md, "Delivery").
inline FleetTiming fleet_timing(const ServerOptions& options) {
  FleetTiming timing;
  timing.lease_s = options.lease_s;
  timing.unnamed_settle_s = options.unnamed_settle_s;
  timing.claim_s = options.unnamed_settle_s + timing.state_period_s;
  timing.confirm_s = options.lease_s + 2.0 * timing.state_period_s;
  timing.memory_s = std::max(options.result_expiry_s, 60.0);
  return timing;
}

inline Uuid sender_of(const fdds::SampleInfo& info) {
  std::array<std::uint8_t, 12> prefix{};
  const auto& value = info.sample_identity.writer_guid().guidPrefix.value;
  std::copy(std::begin(value), std::end(value), prefix.begin());
  return participant_id(prefix);
}

inline double written_of(const fdds::SampleInfo& info) {
  return info.source_timestamp.seconds() + info.source_timestamp.nanosec() * 1e-9;
}

class GraspServer::Impl {
 public:
  explicit Impl(ServerOptions options);

  ~Impl();

  void stop();

  void run();

 private:
  /// A goal sample, when its writer wrote it (wall seconds: the same for every server that
  /// receives it) and the participant of that writer.
  struct IncomingGoal {
    RosGoalRequest request;
    double written = 0.0;
    Uuid sender{};
    std::optional<RosRequestId> ros_reply_to;  ///< Sent by ROS 2's send_goal: reply there.
  };
  struct IncomingCancel {
    wire::CancelRequest_ request;
    Uuid sender{};
  };
  struct ParticipantLost {
    Uuid id;
    bool left = false;  ///< It said goodbye (else its lease ran out).
  };
  struct ParticipantFound {
    Uuid id;
    std::string name;
  };
  struct IncomingRosCancel {
    RosCancelRequest request;
    RosRequestId reply_to;
    Uuid sender{};
  };
  struct IncomingRosResult {
    Uuid goal_id{};
    RosRequestId reply_to;
  };
  using Incoming =
      std::variant<IncomingGoal, IncomingCancel, ServerDirectory::Change, ParticipantLost,
                   ParticipantFound, IncomingRosCancel, IncomingRosResult>;

  /// A refused goal, answered the same way if it comes again (its rejection may not have
  /// reached its client before the client sent it again).
  struct Refusal {
    Uuid client{};
    std::uint64_t fingerprint = 0;
    std::uint32_t epoch = 1;
    std::string reason;
    Clock::time_point when;
  };

  /// A cancel of a goal no server holds, answered "unknown" by the one server that answers
  /// such cancels once the fleet's states have had one period to show a holder.
  struct UnknownCancel {
    Clock::time_point due;
    std::optional<wire::CancelRequest_> keyed;
    std::optional<IncomingRosCancel> ros;
    Uuid goal_id{};
  };

  /// Called by DDS listeners, which may hold a reader's lock: takes only the inbox's own mutex,
  /// never mutex_ (the control thread writes, reaching this participant's own readers, while
  /// holding mutex_).
  void enqueue(Incoming&& incoming);

  void wake_control_loop();

  void handle_locked(Incoming& incoming);

  /// Hands the heap's free pages back to the system, once a second. Goals come and go on many
  /// threads (workers, Fast DDS's), each with its own malloc arena, and what a finished goal
  /// freed stayed resident in whichever arena held it: the soak's RSS crept up by about 10 %
  /// over its first thousand goals with nothing leaked. Trimming keeps RSS what is in use.
  static void release_free_memory();

  /// Rewrites the health file: its modification time says the control loop is alive.
  void touch_health_file() const;

  void log(const std::string& line) const;

  // --- the fleet ---------------------------------------------------------------------------

  void write_state_locked();

  /// The state changed: the control loop writes it once for every change since its last pass
  /// (a burst of goals is one write, not one per goal and per step).
  void publish_state_locked();

  void handle_peer_locked(const ServerDirectory::Change& change);

  void handle_fleet_locked(const std::vector<FleetAction>& actions);

  /// Drops a goal without a result: another server runs it (fenced), or it is handed over.
  void withdraw_locked(const GoalPtr& goal, const std::string& why);

  // --- clients -----------------------------------------------------------------------------

  /// A participant is found: a graspga client gets its own writers now (its first goal is then
  /// answered at once), and one taken for gone is back (a stall of this server or of the
  /// network): it keeps its writers and its goals.
  void handle_participant_found_locked(const Uuid& participant, const std::string& name);

  /// A client that left is gone for good: its writers go at once. One whose lease ran out may
  /// only be out of sight (this server stalled, or the network did): its writers stay a while.
  void handle_participant_lost_locked(const Uuid& participant, bool left);

  /// A client gone for a while: its goals' acceptances and results move to the shared writers
  /// (so observers and `graspga runs --resume` still read them), and its own writers are deleted
  /// (so new clients are not sent their discovery data).
  void retire_gone_clients_locked();

  void cancel_orphans_locked();

  // --- goals -------------------------------------------------------------------------------

  void publish_event_locked(const BookGoal& goal, bool accepted, const std::string& reason);

  /// The client a goal's events and results go to: the one it names, or, with DDS-Security,
  /// its sender when it names none (so they land in the sender's partition, which only the
  /// sender's identity may read).
  Uuid client_of(const IncomingGoal& incoming) const;

  void refuse_locked(const IncomingGoal& incoming, std::uint32_t epoch, std::uint64_t fingerprint,
                     const std::string& reason);

  void handle_goal_locked(IncomingGoal& incoming);

  /// A goal held here came again: its client did not hear the answer yet, or moved the goal
  /// back here, or confirms it after this server stalled. The same goal: never refused.
  void answer_again_locked(IncomingGoal& incoming, const GoalDecision& decision);

  void accept_locked(IncomingGoal& incoming, std::uint32_t epoch, std::uint64_t fingerprint);

  /// With DDS-Security, a cancel reaches only the goals that its sender submitted (its
  /// authenticated participant): to it, others' goals are unknown, so a zero cancel request
  /// cancels all of its own goals and nothing else. Unsecured, anyone may cancel any goal.
  bool may_cancel_locked(const BookGoal& goal, const Uuid& sender) const;

  /// Nobody here holds the goal: true if another server holds it (it answers), or this server
  /// holds it for another.
  bool known_elsewhere_locked(const Uuid& goal_id) const;

  void handle_cancel_locked(const wire::CancelRequest_& request, const Uuid& sender);

  Clock::duration unknown_cancel_wait() const;

  void answer_unknown_cancels_locked();

  // --- the ROS 2 action protocol (docs/ros2.md) -----------------------------------------------

  /// A secured participant whose permissions leave out ROS 2's topics serves graspga's keyed
  /// topics only.
  void serve_ros_protocol();

  void flush_ros_replies_locked();

  /// get_result: a finished goal's result at once; an unfinished one's when it ends. A goal no
  /// server holds is STATUS_UNKNOWN with an empty result (rclcpp's answer), from one server.
  void handle_ros_result_locked(const Uuid& goal_id, const RosRequestId& to);

  void reply_result_locked(const BookGoal& goal, const RosRequestId& to);

  /// cancel_goal as rcl_action_process_cancel_request decides it: an id and no stamp, that
  /// goal (ERROR_UNKNOWN_GOAL_ID if unknown, ERROR_GOAL_TERMINATED if not cancelable); else
  /// every cancelable goal accepted at or before the stamp (a zero stamp: all), plus the named
  /// one. Cancelable: accepted or executing. With several servers, the goal's server answers
  /// for one goal (one server, after a state period, if none holds it), and each server holding
  /// goals for many (the client keeps the first reply).
  void handle_ros_cancel_locked(const IncomingRosCancel& incoming);

  /// A queued goal ends at once; a running one is flagged and ends within one generation.
  void cancel_goal_locked(const GoalPtr& goal, const std::string& why);

  /// A goal's work ended: its result goes out now, or waits for the fleet's word (this server
  /// stalled, and the goal's client may have moved it meanwhile).
  void finish_locked(const GoalPtr& goal, wire_action::PlanGrasps_ResultMessage_&& result);

  void publish_result_locked(const GoalPtr& goal, std::uint32_t epoch);

  void publish_status_locked();

  void expire_results_locked();

  void shutdown_locked(std::unique_lock<std::mutex>& lock);

  // --- workers -----------------------------------------------------------------------------

  void work();

  ServerOptions options_;
  ActionTopics topics_;
  // The inbox is made before the participant: the participant's listener (watch_) enqueues from
  // Fast DDS's threads as soon as the participant exists, while the rest of this object is still
  // being made (a server started beside others aborted locking an inbox mutex not yet made).
  std::mutex inbox_mutex_;  ///< The inbox, stop_requested_ and wake_ only.
  std::condition_variable inbox_changed_;
  std::deque<Incoming> inbox_;
  bool wake_ = false;  ///< Wakes the control loop (a state to write, a reply to flush).
  bool stop_requested_ = false;
  ParticipantWatch watch_;
  std::unique_ptr<Participant> participant_;
  Uuid id_{};
  std::string host_;
  FleetMachine fleet_;
  GoalBook book_;
  std::unique_ptr<KeyedEndpoints> endpoints_;
  std::unique_ptr<RosEndpoints> ros_;
  std::unique_ptr<VizPublisher> viz_;  ///< Null with --viz off.
  /// get_result requests for goals not finished here yet, by goal id.
  std::map<Uuid, std::vector<RosRequestId>> result_waiters_;
  std::map<Uuid, IncomingGoal> shadows_;  ///< Goals naming no server held for another server.
  std::vector<IncomingGoal> deferred_;    ///< Goals naming no server that came before settling.
  std::map<Uuid, Refusal> refusals_;
  std::deque<UnknownCancel> unknown_cancels_;
  std::set<Uuid> peers_;         ///< The other servers this one knows of (for its log).
  std::set<Uuid> servers_seen_;  ///< Every server ever heard of: a loss of one is not a client's.
  /// Clients whose participant was lost, and when their writers are given up.
  std::map<Uuid, Clock::time_point> gone_clients_;

  std::mutex mutex_;          ///< Everything below.
  bool state_dirty_ = false;  ///< The state changed since it was last written.
  std::condition_variable work_available_;
  std::vector<std::thread> workers_;
  bool workers_exit_ = false;
};

}  // namespace graspga::dds
