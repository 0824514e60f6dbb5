#include "dds/grasp_server.h"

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

#include "dds/goal_book.h"
#include "dds/goal_runner.h"
#include "dds/keyed_endpoints.h"
#include "dds/ros_endpoints.h"
#include "protocol/fleet_machine.h"
#include "protocol/status.h"

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using action_msgs::msg::dds_::GoalInfo_;
using action_msgs::msg::dds_::GoalStatus_;
using action_msgs::msg::dds_::GoalStatusArray_;
using GoalPtr = GoalBook::GoalPtr;

namespace {

/// The participant name of graspga's clients (client/cpp): a server makes their own writers as
/// soon as it finds them.
constexpr const char* kClientParticipantName = "graspga_client";

double steady_now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
double wall_now() { return seconds_of(now_stamp()); }

std::string describe(const PlanRequest& request) {
  return request.object_name + ", " + std::to_string(request.points.size()) + " points" +
         (request.normals_given ? "" : " (normals to estimate)") + ", " +
         to_string(request.parameters.search.method) + " " +
         std::to_string(request.parameters.search.population) + " x " +
         std::to_string(request.parameters.search.generations);
}

std::string format_seconds(double seconds) {
  std::ostringstream text;
  text << seconds;
  return text.str();
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// The fleet's timing for a server with these options (docs/dds-contract.md, "Delivery").
FleetTiming fleet_timing(const ServerOptions& options) {
  FleetTiming timing;
  timing.lease_s = options.lease_s;
  timing.unnamed_settle_s = options.unnamed_settle_s;
  timing.claim_s = options.unnamed_settle_s + timing.state_period_s;
  timing.confirm_s = options.lease_s + 2.0 * timing.state_period_s;
  timing.memory_s = std::max(options.result_expiry_s, 60.0);
  return timing;
}

Uuid sender_of(const fdds::SampleInfo& info) {
  std::array<std::uint8_t, 12> prefix{};
  const auto& value = info.sample_identity.writer_guid().guidPrefix.value;
  std::copy(std::begin(value), std::end(value), prefix.begin());
  return participant_id(prefix);
}

double written_of(const fdds::SampleInfo& info) {
  return info.source_timestamp.seconds() + info.source_timestamp.nanosec() * 1e-9;
}

}  // namespace

class GraspServer::Impl {
 public:
  explicit Impl(ServerOptions options)
      : options_(std::move(options)),
        topics_(action_topics(options_.action_name)),
        watch_(
            [this](const Uuid& id, bool left) {
              enqueue(ParticipantLost{id, left});
            },
            [this](const Uuid& id, const std::string& name) {
              enqueue(ParticipantFound{id, name});
            }),
        participant_(std::make_unique<Participant>(
            options_.domain, "graspga_server",
            ParticipantOptions{options_.profile_file, options_.security_dir, options_.lease_s,
                               options_.ros ? "/" : ""},
            &watch_)),
        id_(participant_id(participant_->guid_prefix())),
        fleet_(id_, fleet_timing(options_), steady_now(), wall_now()) {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    host_ = host;
    endpoints_ = std::make_unique<KeyedEndpoints>(
        *participant_, topics_,
        [this](RosGoalRequest&& goal, const fdds::SampleInfo& info) {
          enqueue(IncomingGoal{std::move(goal), written_of(info), sender_of(info), std::nullopt});
        },
        [this](wire::CancelRequest_&& cancel, const fdds::SampleInfo& info) {
          enqueue(IncomingCancel{std::move(cancel), sender_of(info)});
        },
        [this](const ServerDirectory::Change& change) {
          if (change.state.server_id().uuid() != id_) enqueue(change);
        });
    if (options_.ros) serve_ros_protocol();
    std::lock_guard<std::mutex> lock(mutex_);
    publish_status_locked();
    write_state_locked();
  }

  ~Impl() {
    stop();
    for (auto& worker : workers_)
      if (worker.joinable()) worker.join();
    // Entities first: deleting them waits for callbacks in flight, which use the listeners.
    participant_->detach_listeners();
    ros_.reset();
    endpoints_.reset();
    participant_.reset();
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      stop_requested_ = true;
    }
    inbox_changed_.notify_all();
  }

  void run() {
    const int count = std::max(1, options_.workers);
    for (int i = 0; i < count; ++i) workers_.emplace_back([this] { work(); });
    log("serving " + options_.action_name + " on domain " + std::to_string(options_.domain) +
        " with " + std::to_string(count) + " workers as server " + to_string(id_) + " on " + host_);
    auto next_state = Clock::now();
    auto next_release = Clock::now() + std::chrono::seconds(1);
    std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
    while (true) {
      std::deque<Incoming> arrived;
      {
        std::unique_lock<std::mutex> inbox_lock(inbox_mutex_);
        inbox_changed_.wait_for(inbox_lock, std::chrono::milliseconds(200),
                                [this] { return stop_requested_ || !inbox_.empty() || wake_; });
        if (stop_requested_) break;
        arrived.swap(inbox_);
        wake_ = false;
      }
      lock.lock();
      // Time first: after a stall, the losses it caused are told next and must be seen as such.
      handle_fleet_locked(fleet_.on_tick(steady_now(), wall_now()));
      for (Incoming& incoming : arrived) handle_locked(incoming);
      expire_results_locked();
      cancel_orphans_locked();
      retire_gone_clients_locked();
      answer_unknown_cancels_locked();
      flush_ros_replies_locked();
      if (state_dirty_ || Clock::now() >= next_state) {
        write_state_locked();  // every change, and a heartbeat for monitors every second
        next_state = Clock::now() + std::chrono::seconds(1);
      }
      lock.unlock();
      if (Clock::now() >= next_release) {
        release_free_memory();
        next_release = Clock::now() + std::chrono::seconds(1);
      }
      touch_health_file();
    }
    lock.lock();
    shutdown_locked(lock);
  }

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
  void enqueue(Incoming&& incoming) {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      inbox_.push_back(std::move(incoming));
    }
    inbox_changed_.notify_all();
  }

  void wake_control_loop() {
    {
      std::lock_guard<std::mutex> inbox_lock(inbox_mutex_);
      wake_ = true;
    }
    inbox_changed_.notify_all();
  }

  void handle_locked(Incoming& incoming) {
    if (auto* goal = std::get_if<IncomingGoal>(&incoming)) {
      handle_goal_locked(*goal);
    } else if (auto* cancel = std::get_if<IncomingCancel>(&incoming)) {
      handle_cancel_locked(cancel->request, cancel->sender);
    } else if (auto* change = std::get_if<ServerDirectory::Change>(&incoming)) {
      handle_peer_locked(*change);
    } else if (auto* lost = std::get_if<ParticipantLost>(&incoming)) {
      handle_participant_lost_locked(lost->id, lost->left);
    } else if (auto* found = std::get_if<ParticipantFound>(&incoming)) {
      handle_participant_found_locked(found->id, found->name);
    } else if (auto* ros_cancel = std::get_if<IncomingRosCancel>(&incoming)) {
      handle_ros_cancel_locked(*ros_cancel);
    } else if (auto* ros_result = std::get_if<IncomingRosResult>(&incoming)) {
      handle_ros_result_locked(ros_result->goal_id, ros_result->reply_to);
    }
  }

  /// Hands the heap's free pages back to the system, once a second. Goals come and go on many
  /// threads (workers, Fast DDS's), each with its own malloc arena, and what a finished goal
  /// freed stayed resident in whichever arena held it: the soak's RSS crept up by about 10 %
  /// over its first thousand goals with nothing leaked. Trimming keeps RSS what is in use.
  static void release_free_memory() {
#if defined(__GLIBC__)
    ::malloc_trim(0);
#endif
  }

  /// Rewrites the health file: its modification time says the control loop is alive.
  void touch_health_file() const {
    if (options_.health_file.empty()) return;
    std::ofstream(options_.health_file, std::ios::trunc) << "serving\n";
  }

  void log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }

  // --- the fleet ---------------------------------------------------------------------------

  void write_state_locked() {
    const ServerView view = fleet_.own_view();
    wire::ServerState_ state;
    state.server_id().uuid(id_);
    state.host(host_);
    state.pid(static_cast<std::int32_t>(::getpid()));
    state.workers(std::max(1, options_.workers));
    state.max_queued(static_cast<std::int32_t>(options_.max_queued));
    state.accepting(fleet_.accepting());
    state.unnamed_since(stamp_from_seconds(fleet_.unnamed_since()));
    state.incarnation(fleet_.incarnation());
    std::vector<GoalClaim> running, queued;
    for (const GoalClaim& claim : view.running) {
      const GoalPtr goal = book_.find(claim.goal);
      (goal && book_.queued(goal) ? queued : running).push_back(claim);
    }
    state.running(to_wire_claims(running));
    state.queued(to_wire_claims(queued));
    state.recent(to_wire_claims(view.recent));
    state.stamp(now_stamp());
    endpoints_->write_state(state);
    state_dirty_ = false;
  }

  /// The state changed: the control loop writes it once for every change since its last pass
  /// (a burst of goals is one write, not one per goal and per step).
  void publish_state_locked() {
    if (state_dirty_) return;
    state_dirty_ = true;
    wake_control_loop();  // order: mutex_, then inbox_mutex_
  }

  void handle_peer_locked(const ServerDirectory::Change& change) {
    const Uuid peer = change.state.server_id().uuid();
    if (!change.alive) {
      if (peers_.erase(peer))
        log("server " + to_string(peer) + " on " + change.state.host() + " is gone");
      handle_fleet_locked(fleet_.on_peer_lost(peer, steady_now()));
      return;
    }
    servers_seen_.insert(peer);
    if (peers_.insert(peer).second) {
      log("server " + to_string(peer) + " on " + change.state.host() + " joined (" +
          std::to_string(peers_.size() + 1) + " servers)");
    }
    handle_fleet_locked(fleet_.on_peer_state(to_view(change.state), steady_now()));
  }

  void handle_fleet_locked(const std::vector<FleetAction>& actions) {
    for (const FleetAction& action : actions) {
      switch (action.kind) {
        case FleetAction::kWithdraw:
          if (const GoalPtr goal = book_.find(action.goal)) withdraw_locked(goal, action.reason);
          break;
        case FleetAction::kTakeOver: {
          const auto shadow = shadows_.find(action.goal);
          if (shadow == shadows_.end()) {
            fleet_.forget(action.goal);
            break;
          }
          IncomingGoal goal = std::move(shadow->second);
          shadows_.erase(shadow);
          log("goal " + to_string(action.goal) + " taken over at epoch " +
              std::to_string(action.epoch) + ": " + action.reason);
          accept_locked(goal, action.epoch, goal_fingerprint(goal.request.goal()));
          break;
        }
        case FleetAction::kRelease:
          if (const GoalPtr goal = book_.find(action.goal)) {
            log("goal " + to_string(action.goal) +
                ": no other server took it over while this "
                "server was stalled; its held result goes out");
            publish_result_locked(goal, action.epoch);
          }
          break;
        case FleetAction::kForgetShadow:
          shadows_.erase(action.goal);
          break;
        case FleetAction::kRetryDeferred: {
          std::vector<IncomingGoal> due;
          due.swap(deferred_);
          for (IncomingGoal& goal : due) handle_goal_locked(goal);
          break;
        }
        case FleetAction::kStalled:
          log("this server stalled for " + format_seconds(action.seconds) +
              " s (stopped, or starved of CPU): the results of its goals wait until their "
              "clients confirm them here (incarnation " +
              std::to_string(fleet_.incarnation()) + ")");
          publish_state_locked();
          break;
      }
    }
  }

  /// Drops a goal without a result: another server runs it (fenced), or it is handed over.
  void withdraw_locked(const GoalPtr& goal, const std::string& why) {
    book_.unqueue(goal);
    goal->withdrawn = true;
    goal->cancel_requested = true;
    book_.erase(goal->id);
    log("goal " + to_string(goal->id) + " withdrawn: " + why);
    publish_status_locked();
    publish_state_locked();
  }

  // --- clients -----------------------------------------------------------------------------

  /// A participant is found: a graspga client gets its own writers now (its first goal is then
  /// answered at once), and one taken for gone is back (a stall of this server or of the
  /// network): it keeps its writers and its goals.
  void handle_participant_found_locked(const Uuid& participant, const std::string& name) {
    if (name != kClientParticipantName) return;
    if (gone_clients_.erase(participant)) {
      for (auto& [id, goal] : book_.goals())
        if (goal->client_id == participant) goal->orphan_deadline.reset();
      log("client " + to_string(participant) + " is back: its goals go on");
    }
    if (endpoints_->retired(participant)) {
      for (auto& [id, goal] : book_.goals())
        if (goal->client_id == participant) endpoints_->expire(id, participant);  // shared copy
      endpoints_->restore_client(participant);
      for (auto& [id, goal] : book_.goals()) {
        if (goal->client_id != participant) continue;
        publish_event_locked(*goal, true, "");
        if (goal->result && !goal->result_held) endpoints_->publish_result(*goal->result);
      }
      log("client " + to_string(participant) +
          " is back: its results are in its own partition "
          "again");
    }
    endpoints_->prepare_client(participant);
  }

  /// A client that left is gone for good: its writers go at once. One whose lease ran out may
  /// only be out of sight (this server stalled, or the network did): its writers stay a while.
  void handle_participant_lost_locked(const Uuid& participant, bool left) {
    if (servers_seen_.count(participant) || endpoints_->directory().find(participant)) return;
    const auto retire_at = left ? Clock::now() : Clock::now() + seconds(options_.lease_s + 2.0);
    if (const auto gone = gone_clients_.find(participant); gone != gone_clients_.end()) {
      gone->second = std::min(gone->second, retire_at);
      return;
    }
    gone_clients_[participant] = retire_at;
    if (options_.orphan_grace_s <= 0.0) return;
    const auto deadline = Clock::now() + seconds(options_.orphan_grace_s);
    for (auto& [id, goal] : book_.goals()) {
      if (goal->terminal || goal->client_id != participant || goal->orphan_deadline) continue;
      goal->orphan_deadline = deadline;
      log("goal " + to_string(id) + ": its client " + to_string(participant) +
          " is gone; canceling it in " + format_seconds(options_.orphan_grace_s) +
          " s (--orphan-grace) unless it comes back");
    }
  }

  /// A client gone for a while: its goals' acceptances and results move to the shared writers
  /// (so observers and `graspga runs --resume` still read them), and its own writers are deleted
  /// (so new clients are not sent their discovery data).
  void retire_gone_clients_locked() {
    const auto now = Clock::now();
    for (auto it = gone_clients_.begin(); it != gone_clients_.end(); ++it) {
      if (now < it->second || endpoints_->retired(it->first)) continue;
      const Uuid client = it->first;
      if (!endpoints_->retire_client(client)) continue;
      for (auto& [id, goal] : book_.goals()) {
        if (goal->client_id != client) continue;
        publish_event_locked(*goal, true, "");
        if (goal->result && !goal->result_held) endpoints_->publish_result(*goal->result);
      }
      log("client " + to_string(client) + " is gone: its results moved to the shared writers");
    }
  }

  void cancel_orphans_locked() {
    const auto now = Clock::now();
    std::vector<GoalPtr> due;
    for (auto& [id, goal] : book_.goals())
      if (!goal->terminal && goal->orphan_deadline && now >= *goal->orphan_deadline)
        due.push_back(goal);
    for (auto& goal : due) {
      goal->orphan_deadline.reset();
      cancel_goal_locked(goal, "canceled: its client was gone for " +
                                   format_seconds(options_.orphan_grace_s) + " s (--orphan-grace)");
    }
  }

  // --- goals -------------------------------------------------------------------------------

  void publish_event_locked(const BookGoal& goal, bool accepted, const std::string& reason) {
    wire::GoalEvent_ event;
    event.goal_id().uuid(goal.id);
    event.client_id().uuid(goal.client_id);
    event.server_id().uuid(id_);
    event.epoch(goal.epoch);
    event.accepted(accepted);
    event.reason(reason);
    event.stamp(goal.stamp);
    endpoints_->publish_event(event);
  }

  /// The client a goal's events and results go to: the one it names, or, with DDS-Security,
  /// its sender when it names none (so they land in the sender's partition, which only the
  /// sender's identity may read).
  Uuid client_of(const IncomingGoal& incoming) const {
    const Uuid named = incoming.request.goal().client_id().uuid();
    if (participant_->secured() && is_zero(named)) return incoming.sender;
    return named;
  }

  void refuse_locked(const IncomingGoal& incoming, std::uint32_t epoch, std::uint64_t fingerprint,
                     const std::string& reason) {
    const Uuid id = incoming.request.goal_id().uuid();
    BookGoal refused;
    refused.id = id;
    refused.client_id = client_of(incoming);
    refused.epoch = epoch;
    refused.stamp = now_stamp();
    publish_event_locked(refused, false, reason);
    if (incoming.ros_reply_to) ros_->reply_send_goal(*incoming.ros_reply_to, false, refused.stamp);
    if (!is_zero(id))
      refusals_[id] = Refusal{refused.client_id, fingerprint, epoch, reason, Clock::now()};
    log("goal " + to_string(id) + " rejected: " + reason);
  }

  void handle_goal_locked(IncomingGoal& incoming) {
    auto& message = incoming.request;
    const Uuid id = message.goal_id().uuid();
    const Uuid client = client_of(incoming);
    const std::uint32_t epoch = std::max<std::uint32_t>(1, message.goal().epoch());
    if (is_zero(id)) {
      return refuse_locked(incoming, epoch, 0,
                           "goal id is zero (the client must make a random UUID)");
    }
    const Uuid named_client = message.goal().client_id().uuid();
    if (participant_->secured() && !is_zero(named_client) && named_client != incoming.sender) {
      return refuse_locked(incoming, epoch, 0,
                           "client id " + to_string(named_client) +
                               " is not the id of the participant that sent the goal, " +
                               to_string(incoming.sender) +
                               " (security is on: a client sends its own)");
    }
    GoalArrival arrival;
    arrival.goal = id;
    arrival.client = client;
    arrival.named = message.goal().server_id().uuid();
    arrival.epoch = epoch;
    arrival.fingerprint = goal_fingerprint(message.goal());
    arrival.written = incoming.written;
    if (const auto refused = refusals_.find(id);
        refused != refusals_.end() && refused->second.client == client &&
        refused->second.fingerprint == arrival.fingerprint && !fleet_.holds(id)) {
      return refuse_locked(incoming, epoch, arrival.fingerprint, refused->second.reason);
    }
    const GoalDecision decision = fleet_.on_goal(arrival, steady_now(), wall_now());
    switch (decision.kind) {
      case GoalDecision::kIgnore:
        return;
      case GoalDecision::kDefer:
        // Discovery of the other servers may be under way: decide once it has had its time.
        deferred_.push_back(std::move(incoming));
        return;
      case GoalDecision::kShadow:
        shadows_.emplace(id, std::move(incoming));
        return;
      case GoalDecision::kRejectReused:
        return refuse_locked(incoming, epoch, 0, decision.reason);
      case GoalDecision::kAnswerAgain:
        return answer_again_locked(incoming, decision);
      case GoalDecision::kAccept:
        return accept_locked(incoming, decision.epoch, arrival.fingerprint);
    }
  }

  /// A goal held here came again: its client did not hear the answer yet, or moved the goal
  /// back here, or confirms it after this server stalled. The same goal: never refused.
  void answer_again_locked(IncomingGoal& incoming, const GoalDecision& decision) {
    const GoalPtr goal = book_.find(incoming.request.goal_id().uuid());
    if (!goal) return;
    goal->epoch = decision.epoch;
    publish_event_locked(*goal, true, "");
    if (incoming.ros_reply_to) ros_->reply_send_goal(*incoming.ros_reply_to, true, goal->stamp);
    if (decision.adopted) {
      log("goal " + to_string(goal->id) + " confirmed here at epoch " +
          std::to_string(decision.epoch) + " by its client");
      publish_state_locked();
    }
    if (decision.release) {
      publish_result_locked(goal, decision.epoch);
    } else if (goal->terminal && !goal->result_held && goal->result) {
      goal->result->epoch(decision.epoch);
      endpoints_->publish_result(*goal->result);
    }
  }

  void accept_locked(IncomingGoal& incoming, std::uint32_t epoch, std::uint64_t fingerprint) {
    auto& message = incoming.request;
    const Uuid id = message.goal_id().uuid();
    auto refuse = [&](const std::string& reason) {
      fleet_.forget(id);
      refuse_locked(incoming, epoch, fingerprint, reason);
    };
    if (!fleet_.accepting()) return refuse("the server is shutting down");
    if (book_.queue_length() >= options_.max_queued) {
      return refuse("the queue is full: " + std::to_string(book_.queue_length()) +
                    " goals are waiting (--max-queued " + std::to_string(options_.max_queued) +
                    ")");
    }
    auto goal = std::make_shared<BookGoal>();
    goal->id = id;
    goal->client_id = client_of(incoming);
    goal->sender = incoming.sender;
    goal->epoch = epoch;
    goal->via_ros = incoming.ros_reply_to.has_value();
    try {
      // The sample's points are freed as they are converted: accepted or not, the goal does
      // not need them again.
      goal->request = to_plan_request(std::move(message.goal()), options_.limits);
    } catch (const std::exception& error) {
      return refuse(error.what());
    }
    goal->stamp = now_stamp();
    book_.add(goal);
    publish_event_locked(*goal, true, "");
    if (incoming.ros_reply_to) ros_->reply_send_goal(*incoming.ros_reply_to, true, goal->stamp);
    publish_status_locked();
    publish_state_locked();
    log("goal " + to_string(id) + " accepted" +
        (epoch > 1 ? " at epoch " + std::to_string(epoch) : std::string()) + ": " +
        describe(goal->request) + " (client " + to_string(goal->client_id) + ")");
    work_available_.notify_one();
  }

  /// With DDS-Security, a cancel reaches only the goals that its sender submitted (its
  /// authenticated participant): to it, others' goals are unknown, so a zero cancel request
  /// cancels all of its own goals and nothing else. Unsecured, anyone may cancel any goal.
  bool may_cancel_locked(const BookGoal& goal, const Uuid& sender) const {
    return !participant_->secured() || goal.sender == sender;
  }

  /// Nobody here holds the goal: true if another server holds it (it answers), or this server
  /// holds it for another.
  bool known_elsewhere_locked(const Uuid& goal_id) const {
    return fleet_.held_elsewhere(goal_id) || fleet_.shadows(goal_id);
  }

  void handle_cancel_locked(const wire::CancelRequest_& request, const Uuid& sender) {
    const Uuid named = request.server_id().uuid();
    if (!is_zero(named) && named != id_) return;  // for another server
    wire::CancelReply_ reply;
    reply.request_id(request.request_id());
    reply.server_id().uuid(id_);
    const Uuid goal_id = request.goal_id().uuid();
    const Uuid client_id = request.client_id().uuid();
    std::vector<GoalPtr> targets;
    reply.return_code(kCancelErrorNone);
    if (!is_zero(goal_id)) {
      const GoalPtr goal = book_.find(goal_id);
      if (!goal) {
        // Only the goal's holder answers; when no server holds it, one says so, once the
        // fleet's states have had the time to show a holder.
        if (named != id_) {
          if (!known_elsewhere_locked(goal_id) && fleet_.default_replier())
            unknown_cancels_.push_back(
                {Clock::now() + unknown_cancel_wait(), request, {}, goal_id});
          return;
        }
        reply.return_code(kCancelErrorUnknownGoal);
      } else if (!may_cancel_locked(*goal, sender)) {
        reply.return_code(kCancelErrorUnknownGoal);  // to this sender, another's goal is unknown
      } else if (goal->terminal) {
        reply.return_code(kCancelErrorGoalTerminated);
      } else {
        targets.push_back(goal);
      }
    } else {
      for (auto& [id, goal] : book_.goals()) {
        if (!goal->terminal && (is_zero(client_id) || goal->client_id == client_id) &&
            may_cancel_locked(*goal, sender)) {
          targets.push_back(goal);
        }
      }
      if (targets.empty()) {
        // Servers that hold none of the goals stay silent, but for one, so that a cancel of
        // nothing still gets its answer.
        if (is_zero(named) && !fleet_.default_replier()) return;
        reply.return_code(kCancelErrorRejected);  // as rclcpp: nothing to cancel
      }
    }
    for (const auto& goal : targets) {
      GoalInfo_ info;
      info.goal_id().uuid(goal->id);
      info.stamp(goal->stamp);
      reply.goals_canceling().push_back(info);
      cancel_goal_locked(goal, "canceled on request");
    }
    endpoints_->publish_cancel_reply(reply);
    log("cancel request " + to_string(request.request_id().uuid()) + ": " +
        std::to_string(targets.size()) + " goals canceling, code " +
        std::to_string(reply.return_code()));
  }

  Clock::duration unknown_cancel_wait() const {
    return seconds(fleet_.timing().state_period_s + 0.5);
  }

  void answer_unknown_cancels_locked() {
    const auto now = Clock::now();
    while (!unknown_cancels_.empty() && unknown_cancels_.front().due <= now) {
      UnknownCancel pending = std::move(unknown_cancels_.front());
      unknown_cancels_.pop_front();
      if (book_.find(pending.goal_id) || known_elsewhere_locked(pending.goal_id) ||
          !fleet_.default_replier())
        continue;
      if (pending.keyed) {
        wire::CancelReply_ reply;
        reply.request_id(pending.keyed->request_id());
        reply.server_id().uuid(id_);
        reply.return_code(kCancelErrorUnknownGoal);
        endpoints_->publish_cancel_reply(reply);
        log("cancel request " + to_string(pending.keyed->request_id().uuid()) + ": goal " +
            to_string(pending.goal_id) + " is held by no server, code 2");
      } else if (pending.ros) {
        RosCancelResponse reply;
        reply.return_code(kCancelErrorUnknownGoal);
        ros_->reply_cancel(pending.ros->reply_to, reply);
        log("ROS 2 cancel_goal: goal " + to_string(pending.goal_id) +
            " is held by no server, code 2");
      }
    }
  }

  // --- the ROS 2 action protocol (docs/ros2.md) -----------------------------------------------

  /// A secured participant whose permissions leave out ROS 2's topics serves graspga's keyed
  /// topics only.
  void serve_ros_protocol() {
    RosEndpoints::Callbacks callbacks;
    callbacks.send_goal = [this](RosGoalRequest&& goal, const fdds::SampleInfo& info) {
      enqueue(
          IncomingGoal{std::move(goal), written_of(info), sender_of(info), ros_request_id(info)});
    };
    callbacks.cancel_goal = [this](RosCancelRequest&& cancel, const fdds::SampleInfo& info) {
      enqueue(IncomingRosCancel{std::move(cancel), ros_request_id(info), sender_of(info)});
    };
    callbacks.get_result = [this](RosResultRequest&& request, const fdds::SampleInfo& info) {
      enqueue(IncomingRosResult{request.goal_id().uuid(), ros_request_id(info)});
    };
    callbacks.reply_deliverable = [this] { wake_control_loop(); };
    try {
      ros_ = std::make_unique<RosEndpoints>(
          *participant_, options_.action_name, options_.ros_graph, options_.ros_node_namespace,
          options_.ros_node_name,
          std::vector<fdds::DataWriter*>{endpoints_->feedback_writer(),
                                         endpoints_->status_writer()},
          std::move(callbacks));
    } catch (const SecurityError& error) {
      log(std::string("ROS 2 action protocol off: ") + error.what());
    }
  }

  void flush_ros_replies_locked() {
    if (!ros_) return;
    if (const int dropped = ros_->flush(); dropped > 0) {
      log(std::to_string(dropped) +
          " ROS 2 service replies dropped: their client's reply reader never matched in 5 s");
    }
    // get_result requests for goals that no server here or elsewhere holds any more.
    for (auto it = result_waiters_.begin(); it != result_waiters_.end();) {
      const bool held = book_.find(it->first) || known_elsewhere_locked(it->first);
      it = held ? std::next(it) : result_waiters_.erase(it);
    }
  }

  /// get_result: a finished goal's result at once; an unfinished one's when it ends. A goal no
  /// server holds is STATUS_UNKNOWN with an empty result (rclcpp's answer), from one server.
  void handle_ros_result_locked(const Uuid& goal_id, const RosRequestId& to) {
    if (!ros_) return;
    if (const GoalPtr goal = book_.find(goal_id)) {
      if (goal->terminal && !goal->result_held) {
        reply_result_locked(*goal, to);
      } else {
        result_waiters_[goal_id].push_back(to);
      }
      return;
    }
    if (known_elsewhere_locked(goal_id)) {
      result_waiters_[goal_id].push_back(to);  // its server answers; kept for a take-over
      return;
    }
    if (!fleet_.default_replier()) return;
    RosResultResponse reply;
    reply.status(kStatusUnknown);
    ros_->reply_result(to, reply);
  }

  void reply_result_locked(const BookGoal& goal, const RosRequestId& to) {
    RosResultResponse reply;
    reply.status(goal.status);
    if (goal.result) {
      reply.result(goal.result->result());
    } else {
      reply.result().message("the result is on " + topics_.result +
                             " (graspga's keyed contract): the goal came from a graspga client");
    }
    ros_->reply_result(to, reply);
  }

  /// cancel_goal as rcl_action_process_cancel_request decides it: an id and no stamp, that
  /// goal (ERROR_UNKNOWN_GOAL_ID if unknown, ERROR_GOAL_TERMINATED if not cancelable); else
  /// every cancelable goal accepted at or before the stamp (a zero stamp: all), plus the named
  /// one. Cancelable: accepted or executing. With several servers, the goal's server answers
  /// for one goal (one server, after a state period, if none holds it), and each server holding
  /// goals for many (the client keeps the first reply).
  void handle_ros_cancel_locked(const IncomingRosCancel& incoming) {
    const auto& info = incoming.request.goal_info();
    const Uuid goal_id = info.goal_id().uuid();
    const bool by_id = !is_zero(goal_id);
    const bool by_stamp = info.stamp().sec() != 0 || info.stamp().nanosec() != 0;
    const auto cancelable = [&](const BookGoal& goal) {
      return !goal.terminal && goal.status != kStatusCanceling &&
             may_cancel_locked(goal, incoming.sender);
    };
    RosCancelResponse reply;
    reply.return_code(kCancelErrorNone);
    std::vector<GoalPtr> targets;
    if (by_id && !by_stamp) {
      const GoalPtr goal = book_.find(goal_id);
      if (!goal) {
        if (!known_elsewhere_locked(goal_id) && fleet_.default_replier())
          unknown_cancels_.push_back({Clock::now() + unknown_cancel_wait(), {}, incoming, goal_id});
        return;
      }
      if (!may_cancel_locked(*goal, incoming.sender)) {
        reply.return_code(kCancelErrorUnknownGoal);
      } else if (!cancelable(*goal)) {
        reply.return_code(kCancelErrorGoalTerminated);
      } else {
        targets.push_back(goal);
      }
    } else {
      for (auto& [id, goal] : book_.goals()) {
        const bool in_time = !by_stamp || stamp_before_or_at(goal->stamp, info.stamp());
        if (cancelable(*goal) && (in_time || (by_id && id == goal_id))) targets.push_back(goal);
      }
      if (targets.empty() && !fleet_.default_replier()) return;
    }
    for (const auto& goal : targets) {
      GoalInfo_ canceling;
      canceling.goal_id().uuid(goal->id);
      canceling.stamp(goal->stamp);
      reply.goals_canceling().push_back(canceling);
      cancel_goal_locked(goal, "canceled on request");
    }
    ros_->reply_cancel(incoming.reply_to, reply);
    log("ROS 2 cancel_goal: " + std::to_string(targets.size()) + " goals canceling, code " +
        std::to_string(reply.return_code()));
  }

  /// A queued goal ends at once; a running one is flagged and ends within one generation.
  void cancel_goal_locked(const GoalPtr& goal, const std::string& why) {
    if (goal->status == kStatusCanceling || goal->terminal) return;
    if (book_.unqueue(goal)) {
      wire_action::PlanGrasps_ResultMessage_ result;
      result.goal_id().uuid(goal->id);
      result.status(kStatusCanceled);
      result.result().message(why + " before it started");
      finish_locked(goal, std::move(result));
      return;
    }
    goal->cancel_reason = why;
    goal->cancel_requested = true;
    goal->status = kStatusCanceling;
    publish_status_locked();
  }

  /// A goal's work ended: its result goes out now, or waits for the fleet's word (this server
  /// stalled, and the goal's client may have moved it meanwhile).
  void finish_locked(const GoalPtr& goal, wire_action::PlanGrasps_ResultMessage_&& result) {
    result.client_id().uuid(goal->client_id);
    result.server_id().uuid(id_);
    goal->result = std::make_shared<wire_action::PlanGrasps_ResultMessage_>(std::move(result));
    goal->terminal = true;
    goal->finished = Clock::now();
    // The object is not needed any more, and a server holds finished goals for the result
    // expiry: of a 300-point goal, the points were half of what a finished goal kept.
    goal->request = PlanRequest{};
    const ResultDecision decision = fleet_.on_finished(goal->id, steady_now());
    if (!decision.publish) {
      goal->result_held = true;
      log("goal " + to_string(goal->id) + " " + status_name(goal->result->status()) +
          ", but this server stalled: its result is held until its client confirms the goal");
      publish_state_locked();
      return;
    }
    publish_result_locked(goal, decision.epoch);
  }

  void publish_result_locked(const GoalPtr& goal, std::uint32_t epoch) {
    goal->result_held = false;
    goal->epoch = epoch;
    goal->result->epoch(epoch);
    goal->status = goal->result->status();
    // Logged before the result goes out: a client that holds a result can always find the line
    // of the server that sent it, even when that server is killed the next instant.
    log("goal " + to_string(goal->id) + " " + status_name(goal->status) + ": " +
        goal->result->result().message());
    endpoints_->publish_result(*goal->result);
    publish_status_locked();
    publish_state_locked();
    if (auto waiting = result_waiters_.find(goal->id); waiting != result_waiters_.end()) {
      for (const auto& to : waiting->second) reply_result_locked(*goal, to);
      result_waiters_.erase(waiting);
    }
  }

  void publish_status_locked() {
    GoalStatusArray_ array;
    for (const auto& [id, goal] : book_.goals()) {
      GoalStatus_ status;
      status.goal_info().goal_id().uuid(id);
      status.goal_info().stamp(goal->stamp);
      status.status(goal->result_held ? kStatusExecuting : goal->status);
      array.status_list().push_back(status);
    }
    endpoints_->publish_status(array);
  }

  void expire_results_locked() {
    const auto due =
        book_.expired(Clock::now(), std::chrono::duration<double>(options_.result_expiry_s),
                      options_.max_results);
    for (const auto& [id, by_age] : due) {
      const GoalPtr goal = book_.find(id);
      endpoints_->expire(id, goal->client_id);
      log("goal " + to_string(id) + " result expired" +
          (by_age
               ? std::string()
               : " (more than " + std::to_string(options_.max_results) + " finished goals kept)"));
      fleet_.expire(id);
      book_.erase(id);
    }
    if (due.empty()) return;
    publish_status_locked();
    for (auto it = gone_clients_.begin(); it != gone_clients_.end();) {
      const Uuid client = it->first;
      const bool holds =
          std::any_of(book_.goals().begin(), book_.goals().end(),
                      [&](const auto& goal) { return goal.second->client_id == client; });
      if (holds) {
        ++it;
        continue;
      }
      endpoints_->forget_retired(client);
      it = gone_clients_.erase(it);
    }
    for (auto it = refusals_.begin(); it != refusals_.end();) {
      const bool old = Clock::now() - it->second.when > seconds(options_.result_expiry_s);
      it = old ? refusals_.erase(it) : std::next(it);
    }
  }

  void shutdown_locked(std::unique_lock<std::mutex>& lock) {
    fleet_.stop_accepting();
    write_state_locked();  // accepting: false
    std::vector<std::string> peers;
    for (const ServerView& server : fleet_.fleet())
      if (server.id != id_ && server.accepting) peers.push_back(to_string(server.id));
    std::vector<GoalPtr> open;
    for (auto& [id, goal] : book_.goals())
      if (!goal->terminal) open.push_back(goal);
    if (!peers.empty()) {
      log("shutting down: handing " + std::to_string(open.size()) + " goals over to " +
          std::to_string(peers.size()) + " other servers");
      for (auto& goal : open) {
        fleet_.give_up(goal->id, steady_now());
        withdraw_locked(goal, "handed over (this server is shutting down)");
      }
    } else {
      log("shutting down: no other server to hand goals over to; canceling every queued and "
          "running goal");
      for (auto& goal : open)
        cancel_goal_locked(goal, "server shut down with no other server to hand it over to");
    }
    workers_exit_ = true;
    work_available_.notify_all();
    lock.unlock();
    for (auto& worker : workers_) worker.join();
    workers_.clear();
    std::deque<Incoming> arrived;
    {
      std::lock_guard<std::mutex> inbox_lock(inbox_mutex_);
      arrived.swap(inbox_);
    }
    lock.lock();
    for (auto& incoming : arrived) {
      if (auto* goal = std::get_if<IncomingGoal>(&incoming)) {
        const Uuid named = goal->request.goal().server_id().uuid();
        if (is_zero(named) ? !peers.empty() : named != id_) continue;
        accept_locked(*goal, std::max<std::uint32_t>(1, goal->request.goal().epoch()), 0);
      }
    }
    // Leaving: clients and peers see the instance disposed and move this server's goals.
    endpoints_->dispose_state(id_);
    lock.unlock();
    endpoints_->wait_for_acknowledgments(std::chrono::seconds(2));
    log("stopped");
    lock.lock();
  }

  // --- workers -----------------------------------------------------------------------------

  void work() {
    while (true) {
      GoalPtr goal;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_available_.wait(lock, [this] { return workers_exit_ || book_.queue_length() > 0; });
        goal = book_.next_queued();
        if (!goal) return;
      }
      // graspga clients send their participant's GUID prefix as client id; others get no wait.
      if (!is_zero(goal->client_id))
        endpoints_->wait_for_feedback_reader(guid_prefix_of(goal->client_id),
                                             std::chrono::seconds(2));
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (goal->terminal || goal->withdrawn) continue;  // canceled or withdrawn while waiting
        goal->status = kStatusExecuting;
        publish_status_locked();
        publish_state_locked();
        log("goal " + to_string(goal->id) + " executing");
      }
      wire_action::PlanGrasps_ResultMessage_ result = run_goal(
          *goal, options_.evaluator,
          [this](const wire_action::PlanGrasps_FeedbackMessage_& feedback) {
            endpoints_->publish_feedback(
                const_cast<wire_action::PlanGrasps_FeedbackMessage_&>(feedback));
          },
          [this, &goal] {
            std::lock_guard<std::mutex> lock(mutex_);
            return goal->cancel_reason;
          });
      std::lock_guard<std::mutex> lock(mutex_);
      if (goal->withdrawn) continue;  // another server runs it
      finish_locked(goal, std::move(result));
    }
  }

  ServerOptions options_;
  ActionTopics topics_;
  ParticipantWatch watch_;
  std::unique_ptr<Participant> participant_;
  Uuid id_{};
  std::string host_;
  FleetMachine fleet_;
  GoalBook book_;
  std::unique_ptr<KeyedEndpoints> endpoints_;
  std::unique_ptr<RosEndpoints> ros_;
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

  std::mutex mutex_;          ///< Everything below but the inbox.
  std::mutex inbox_mutex_;    ///< The inbox, stop_requested_ and wake_ only.
  bool state_dirty_ = false;  ///< The state changed since it was last written.
  bool wake_ = false;         ///< Wakes the control loop (a state to write, a reply to flush).
  std::condition_variable inbox_changed_;
  std::condition_variable work_available_;
  std::deque<Incoming> inbox_;
  std::vector<std::thread> workers_;
  bool stop_requested_ = false;
  bool workers_exit_ = false;
};

GraspServer::GraspServer(ServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
GraspServer::~GraspServer() = default;
void GraspServer::run() { impl_->run(); }
void GraspServer::stop() { impl_->stop(); }

}  // namespace graspga::dds
