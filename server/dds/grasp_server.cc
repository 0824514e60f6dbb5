#include "dds/grasp_server.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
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

#include "action_msgsPubSubTypes.h"
#include "core/grasp_evaluator.h"
#include "core/normal_estimation.h"
#include "core/planner.h"
#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/fleet.h"
#include "protocol/participant.h"
#include "protocol/ros2_services.h"
#include "protocol/status.h"
#include "protocol/take_listener.h"

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using action_msgs::msg::dds_::GoalInfo_;
using action_msgs::msg::dds_::GoalStatus_;
using action_msgs::msg::dds_::GoalStatusArray_;
using RosCancelRequest = action_msgs::srv::dds_::CancelGoal_Request_;
using RosCancelResponse = action_msgs::srv::dds_::CancelGoal_Response_;
using RosResultRequest = graspga_interfaces::action::dds_::PlanGrasps_GetResult_Request_;
using RosResultResponse = graspga_interfaces::action::dds_::PlanGrasps_GetResult_Response_;

namespace {

/// A goal the server knows of, from acceptance until its result expires.
struct Goal {
  Uuid id{};
  Uuid client_id{};
  Uuid sender{};  ///< The participant whose writer sent the goal (a cancel's scope when secured).
  builtin_interfaces::msg::dds_::Time_ stamp;
  PlanRequest request;  ///< Released when the goal ends: a finished goal keeps only its result.
  std::atomic<bool> cancel_requested{false};
  std::string cancel_reason;  ///< Why it was canceled (set under the server mutex before the flag).
  std::int8_t status = kStatusAccepted;
  bool terminal = false;
  bool unnamed = false;    ///< The goal named no server: this one took it by rendezvous.
  bool withdrawn = false;  ///< Given up without a result: another server runs it.
  std::optional<Clock::time_point> orphan_deadline;  ///< Its client is gone: cancel then.
  /// The result, while only its client's own writer holds it (see retire_client_writers_locked),
  /// or for ROS 2's get_result service if the goal came by ROS 2's send_goal.
  std::shared_ptr<wire_action::PlanGrasps_ResultMessage_> result;
  bool via_ros = false;  ///< Sent by ROS 2's send_goal service.
  Clock::time_point finished;
};

std::string describe(const PlanRequest& request) {
  return request.object_name + ", " + std::to_string(request.points.size()) + " points" +
         (request.normals_given ? "" : " (normals to estimate)") + ", " +
         to_string(request.parameters.search.method) + " " +
         std::to_string(request.parameters.search.population) + " x " +
         std::to_string(request.parameters.search.generations);
}

/// Remembers the participants whose feedback readers the feedback writer has matched, so a goal
/// starts only once its client will hear its feedback (discovery is not symmetric in time: the
/// client may see the server's writer before the server sees the client's reader).
class FeedbackReaders final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  using Prefix = std::array<std::uint8_t, 12>;

  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    if (status.current_count_change <= 0) return;
    Prefix prefix{};
    for (std::size_t i = 0; i < prefix.size(); ++i)
      prefix[i] = status.last_subscription_handle.value[i];
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seen_.insert(prefix);
    }
    changed_.notify_all();
  }

  /// Waits until a reader of the participant `prefix` has matched, or the timeout passes.
  bool wait_for(const Prefix& prefix, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return seen_.count(prefix) != 0; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<Prefix> seen_;
};

}  // namespace

class GraspServer::Impl {
 public:
  explicit Impl(ServerOptions options)
      : options_(std::move(options)),
        topics_(action_topics(options_.action_name)),
        participants_([this](const Uuid& id) { enqueue_incoming(ParticipantLost{id}); }),
        participant_(std::make_unique<Participant>(
            options_.domain, "graspga_server",
            ParticipantOptions{options_.profile_file, options_.security_dir, options_.lease_s,
                               options_.ros ? "/" : ""},
            &participants_)),
        id_(participant_id(participant_->guid_prefix())),
        goal_listener_([this](wire_action::PlanGrasps_SendGoal_Request_&& goal,
                              const fdds::SampleInfo& info) {
          Stamp written;
          written.sec(info.source_timestamp.seconds());
          written.nanosec(info.source_timestamp.nanosec());
          enqueue_incoming(IncomingGoal{std::move(goal), written, sender_of(info), std::nullopt});
        }),
        cancel_listener_([this](wire::CancelRequest_&& cancel, const fdds::SampleInfo& info) {
          enqueue_incoming(IncomingCancel{std::move(cancel), sender_of(info)});
        }),
        directory_([this](const ServerDirectory::Change& change) {
          if (change.state.server_id().uuid() != id_) enqueue_incoming(change);
        }),
        ros_goal_listener_(
            [this](wire_action::PlanGrasps_SendGoal_Request_&& goal, const fdds::SampleInfo& info) {
              Stamp written;
              written.sec(info.source_timestamp.seconds());
              written.nanosec(info.source_timestamp.nanosec());
              enqueue_incoming(
                  IncomingGoal{std::move(goal), written, sender_of(info), ros_request_id(info)});
            }),
        ros_cancel_listener_([this](RosCancelRequest&& cancel, const fdds::SampleInfo& info) {
          enqueue_incoming(
              IncomingRosCancel{std::move(cancel), ros_request_id(info), sender_of(info)});
        }),
        ros_result_listener_([this](RosResultRequest&& request, const fdds::SampleInfo& info) {
          enqueue_incoming(IncomingRosResult{request.goal_id().uuid(), ros_request_id(info)});
        }),
        send_goal_replies_([this] { wake_control_loop(); }),
        cancel_goal_replies_([this] { wake_control_loop(); }),
        get_result_replies_([this] { wake_control_loop(); }) {
    using namespace graspga_interfaces::action::dds_;
    using namespace graspga_interfaces::msg::dds_;
    unnamed_since_ = stamp_from_seconds(seconds_of(now_stamp()) + options_.unnamed_settle_s);
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    host_ = host;
    goal_event_writer_ =
        participant_->writer(participant_->topic<GoalEvent_PubSubType>(topics_.goal_event),
                             writer_qos(TopicKind::kEvent));
    cancel_reply_writer_ =
        participant_->writer(participant_->topic<CancelReply_PubSubType>(topics_.cancel_reply),
                             writer_qos(TopicKind::kEvent));
    feedback_writer_ = participant_->writer(
        participant_->topic<PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
        writer_qos(TopicKind::kFeedback), &feedback_readers_);
    status_writer_ = participant_->writer(
        participant_->topic<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(topics_.status),
        writer_qos(TopicKind::kStatus));
    result_writer_ = participant_->writer(
        participant_->topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
        writer_qos(TopicKind::kResult));
    state_writer_ =
        participant_->writer(participant_->topic<ServerState_PubSubType>(topics_.servers),
                             writer_qos(TopicKind::kEvent));
    participant_->reader(participant_->topic<ServerState_PubSubType>(topics_.servers),
                         reader_qos(TopicKind::kEvent), &directory_);
    participant_->reader(participant_->topic<PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
                         reader_qos(TopicKind::kRequest), &goal_listener_);
    participant_->reader(participant_->topic<CancelRequest_PubSubType>(topics_.cancel),
                         reader_qos(TopicKind::kRequest), &cancel_listener_);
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
        inbox_changed_.wait_for(inbox_lock, std::chrono::milliseconds(200), [this] {
          return stop_requested_ || !inbox_.empty() || state_wake_;
        });
        if (stop_requested_) break;
        arrived.swap(inbox_);
        state_wake_ = false;
      }
      lock.lock();
      for (Incoming& incoming : arrived) handle_locked(incoming);
      if (!deferred_.empty() && stamp_before_or_at(unnamed_since_, now_stamp())) {
        std::vector<IncomingGoal> due;
        due.swap(deferred_);
        for (IncomingGoal& goal : due) handle_goal_locked(goal);
      }
      expire_results_locked();
      cancel_orphans_locked();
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
  /// A goal sample, when its writer wrote it (the same for every server that receives it) and
  /// the participant of that writer.
  struct IncomingGoal {
    wire_action::PlanGrasps_SendGoal_Request_ request;
    Stamp written;
    Uuid sender{};
    std::optional<RosRequestId> ros_reply_to;  ///< Sent by ROS 2's send_goal: reply there.
  };
  /// A cancel request and the participant of the writer that sent it.
  struct IncomingCancel {
    wire::CancelRequest_ request;
    Uuid sender{};
  };
  struct ParticipantLost {
    Uuid id;
  };
  /// ROS 2's cancel_goal and get_result requests, with the id their replies go to.
  struct IncomingRosCancel {
    RosCancelRequest request;
    RosRequestId reply_to;
    Uuid sender{};
  };
  struct IncomingRosResult {
    Uuid goal_id{};
    RosRequestId reply_to;
  };
  using Incoming = std::variant<IncomingGoal, IncomingCancel, ServerDirectory::Change,
                                ParticipantLost, IncomingRosCancel, IncomingRosResult>;

  /// The participant id of a sample's writer. With DDS-Security it is authenticated: a
  /// participant's GUID prefix is bound to its certificate during the handshake.
  static Uuid sender_of(const fdds::SampleInfo& info) {
    std::array<std::uint8_t, 12> prefix{};
    const auto& value = info.sample_identity.writer_guid().guidPrefix.value;
    std::copy(std::begin(value), std::end(value), prefix.begin());
    return participant_id(prefix);
  }

  /// A goal that names no server and that another server took: kept, so that if that server
  /// is lost the goal runs here or on another survivor.
  struct Shadow {
    IncomingGoal goal;
    Uuid owner{};
    bool listed = false;  ///< The owner's state has listed it (so unlisting means finished).
    Clock::time_point seen;
  };

  /// Called by DDS listeners, which may hold a reader's lock: takes only the inbox's own mutex,
  /// never mutex_ (the control thread writes, reaching this participant's own readers, while
  /// holding mutex_).
  void enqueue_incoming(Incoming&& incoming) {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      inbox_.push_back(std::move(incoming));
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
      handle_participant_lost_locked(lost->id);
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

  wire::ServerState_ own_state_locked() const {
    wire::ServerState_ state;
    state.server_id().uuid(id_);
    state.host(host_);
    state.pid(static_cast<std::int32_t>(::getpid()));
    state.workers(std::max(1, options_.workers));
    state.max_queued(static_cast<std::int32_t>(options_.max_queued));
    state.accepting(!shutting_down_);
    state.unnamed_since(unnamed_since_);
    for (const auto& [id, goal] : goals_) {
      if (goal->terminal) continue;
      unique_identifier_msgs::msg::dds_::UUID_ uuid;
      uuid.uuid(id);
      const bool waiting = std::find(queued_.begin(), queued_.end(), goal) != queued_.end();
      (waiting ? state.queued() : state.running()).push_back(uuid);
    }
    state.stamp(now_stamp());
    return state;
  }

  /// Writes the server's state now.
  void write_state_locked() {
    wire::ServerState_ state = own_state_locked();
    state_writer_->write(&state);
    state_dirty_ = false;
  }

  /// The state changed: the control loop writes it once for every change since its last pass
  /// (a burst of goals is one write, not one per goal and per step).
  void publish_state_locked() {
    if (state_dirty_) return;
    state_dirty_ = true;
    {
      std::lock_guard<std::mutex> inbox_lock(inbox_mutex_);  // order: mutex_, then inbox_mutex_
      state_wake_ = true;
    }
    inbox_changed_.notify_all();
  }

  /// Every live server as this one sees it: the peers' advertised states and its own.
  std::vector<wire::ServerState_> fleet_locked() const {
    std::vector<wire::ServerState_> fleet;
    for (auto& peer : directory_.servers())
      if (peer.server_id().uuid() != id_) fleet.push_back(peer);
    fleet.push_back(own_state_locked());
    return fleet;
  }

  void handle_peer_locked(const ServerDirectory::Change& change) {
    const Uuid peer = change.state.server_id().uuid();
    if (!change.alive) {
      peers_.erase(peer);
      log("server " + to_string(peer) + " on " + change.state.host() + " is gone");
      reassign_shadows_locked(peer);
      return;
    }
    if (peers_.insert(peer).second) {
      log("server " + to_string(peer) + " on " + change.state.host() + " joined (" +
          std::to_string(peers_.size() + 1) + " servers)");
    }
    const std::set<Uuid> listed = listed_goals(change.state);
    for (const Uuid& id : listed) {
      // Two servers run the same unnamed goal only if they disagreed on who takes it (a
      // discovery race); the one with the lower rendezvous score gives it up.
      const auto found = goals_.find(id);
      if (found != goals_.end() && found->second->unnamed && !found->second->terminal &&
          rendezvous_score(id, peer) > rendezvous_score(id, id_)) {
        withdraw_locked(found->second, "server " + to_string(peer) + " runs it too");
      }
      if (auto shadow = shadows_.find(id); shadow != shadows_.end()) {
        shadow->second.owner = peer;
        shadow->second.listed = true;
      }
    }
    for (auto it = shadows_.begin(); it != shadows_.end();) {
      const bool finished =
          it->second.owner == peer && it->second.listed && !listed.count(it->first);
      if (finished) held_elsewhere_[it->first] = Clock::now();
      it = finished ? shadows_.erase(it) : std::next(it);
    }
  }

  /// The goals that name no server and that `lost` had taken go to the highest-scoring
  /// survivor; this server runs those that fall to it.
  void reassign_shadows_locked(const Uuid& lost) {
    std::vector<IncomingGoal> mine;
    const auto fleet = fleet_locked();
    for (auto it = shadows_.begin(); it != shadows_.end();) {
      if (it->second.owner != lost) {
        ++it;
        continue;
      }
      const auto owner = unnamed_goal_owner(fleet, it->first, it->second.goal.written);
      if (owner && *owner == id_) {
        mine.push_back(std::move(it->second.goal));
        it = shadows_.erase(it);
      } else {
        if (owner) it->second.owner = *owner;
        it->second.listed = false;
        ++it;
      }
    }
    for (auto& goal : mine) {
      log("goal " + to_string(goal.request.goal_id().uuid()) + " taken over from lost server " +
          to_string(lost));
      accept_locked(goal);
    }
  }

  void handle_participant_lost_locked(const Uuid& participant) {
    if (directory_.find(participant)) return;  // a server, not a client
    retire_client_writers_locked(participant);
    if (options_.orphan_grace_s <= 0.0) return;
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options_.orphan_grace_s));
    for (auto& [id, goal] : goals_) {
      if (goal->terminal || goal->client_id != participant || goal->orphan_deadline) continue;
      goal->orphan_deadline = deadline;
      log("goal " + to_string(id) + ": its client " + to_string(participant) +
          " is gone; canceling it in " + format_seconds(options_.orphan_grace_s) +
          " s (--orphan-grace)");
    }
  }

  void cancel_orphans_locked() {
    const auto now = Clock::now();
    std::vector<std::shared_ptr<Goal>> due;
    for (auto& [id, goal] : goals_)
      if (!goal->terminal && goal->orphan_deadline && now >= *goal->orphan_deadline)
        due.push_back(goal);
    for (auto& goal : due) {
      goal->orphan_deadline.reset();
      cancel_goal_locked(goal, "canceled: its client was gone for " +
                                   format_seconds(options_.orphan_grace_s) + " s (--orphan-grace)");
    }
  }

  static std::string format_seconds(double seconds) {
    std::ostringstream text;
    text << seconds;
    return text.str();
  }

  /// Drops a goal without a result: another server runs it (a duplicate, or a hand-over).
  void withdraw_locked(const std::shared_ptr<Goal>& goal, const std::string& why) {
    const auto queued = std::find(queued_.begin(), queued_.end(), goal);
    if (queued != queued_.end()) queued_.erase(queued);
    goal->withdrawn = true;
    goal->cancel_requested = true;
    goal->terminal = true;
    goals_.erase(goal->id);
    held_elsewhere_[goal->id] = Clock::now();
    log("goal " + to_string(goal->id) + " withdrawn: " + why);
    publish_status_locked();
    publish_state_locked();
  }

  // --- goals -------------------------------------------------------------------------------

  /// The writers of one client's goal events and results, in its partition.
  struct ClientWriters {
    fdds::DataWriter* event = nullptr;
    fdds::DataWriter* result = nullptr;
  };

  /// The writers for `client`'s samples: its own, made the first time (in the control thread,
  /// never in a listener); the shared ones, in the default partition, for a zero id or a client
  /// that is gone.
  ClientWriters writers_for_locked(const Uuid& client) {
    if (is_zero(client) || gone_clients_.count(client)) return {goal_event_writer_, result_writer_};
    auto& writers = client_writers_[client];
    if (writers.event == nullptr) {
      using namespace graspga_interfaces::action::dds_;
      const std::vector<std::string> partition{client_partition(client)};
      writers.event =
          participant_->writer(participant_->topic<wire::GoalEvent_PubSubType>(topics_.goal_event),
                               writer_qos(TopicKind::kEvent), nullptr, partition);
      writers.result = participant_->writer(
          participant_->topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
          writer_qos(TopicKind::kResult), nullptr, partition);
    }
    return writers;
  }

  /// A client is gone: its goals' acceptances and results move to the shared writers (so
  /// observers and `graspga runs --resume` still read them), and its own writers are deleted (so
  /// new clients are not sent their discovery data).
  void retire_client_writers_locked(const Uuid& client) {
    const auto found = client_writers_.find(client);
    gone_clients_.insert(client);
    if (found == client_writers_.end()) return;
    for (auto& [id, goal] : goals_) {
      if (goal->client_id != client) continue;
      wire::GoalEvent_ event;
      event.goal_id().uuid(id);
      event.client_id().uuid(client);
      event.server_id().uuid(id_);
      event.accepted(true);
      event.stamp(goal->stamp);
      goal_event_writer_->write(&event);
      if (goal->result) {
        write_result(result_writer_, *goal->result);
        if (!goal->via_ros) goal->result.reset();  // the shared writer's history holds it now
      }
    }
    participant_->delete_writer(found->second.event);
    participant_->delete_writer(found->second.result);
    client_writers_.erase(found);
    log("client " + to_string(client) + " is gone: its results moved to the shared writers");
  }

  void publish_goal_event(const Uuid& id, const Uuid& client_id, bool accepted,
                          const std::string& reason) {
    wire::GoalEvent_ event;
    event.goal_id().uuid(id);
    event.client_id().uuid(client_id);
    event.server_id().uuid(id_);
    event.accepted(accepted);
    event.reason(reason);
    event.stamp(now_stamp());
    writers_for_locked(client_id).event->write(&event);
  }

  void handle_goal_locked(IncomingGoal& incoming) {
    const auto& message = incoming.request;
    const Uuid named = message.goal().server_id().uuid();
    const Uuid id = message.goal_id().uuid();
    if (!is_zero(named) && named != id_) {  // another server's goal
      held_elsewhere_[id] = Clock::now();
      return;
    }
    if (is_zero(named) && !is_zero(id) && goals_.count(id) == 0) {
      if (!stamp_before_or_at(unnamed_since_, now_stamp())) {
        // Discovery of the other servers may be under way: decide once it has had its time.
        deferred_.push_back(std::move(incoming));
        return;
      }
      const auto owner = unnamed_goal_owner(fleet_locked(), id, incoming.written);
      if (owner && *owner != id_) {
        shadows_[id] = Shadow{incoming, *owner, false, Clock::now()};
        return;
      }
    }
    accept_locked(incoming);
  }

  void accept_locked(IncomingGoal& incoming) {
    auto& message = incoming.request;
    const Uuid id = message.goal_id().uuid();
    const Uuid client_id = message.goal().client_id().uuid();
    const std::string name = to_string(id);
    auto reject = [&](const std::string& reason) {
      publish_goal_event(id, client_id, false, reason);
      if (incoming.ros_reply_to) reply_send_goal(*incoming.ros_reply_to, false, now_stamp());
      log("goal " + name + " rejected: " + reason);
    };
    if (is_zero(id)) return reject("goal id is zero (the client must make a random UUID)");
    if (goals_.count(id) != 0) return reject("duplicate goal id " + name);
    if (shutting_down_) return reject("the server is shutting down");
    if (participant_->secured() && !is_zero(client_id) && client_id != incoming.sender) {
      return reject("client id " + to_string(client_id) +
                    " is not the id of the participant that sent the goal, " +
                    to_string(incoming.sender) + " (security is on: a client sends its own)");
    }
    auto goal = std::make_shared<Goal>();
    try {
      // The sample's points are freed as they are converted: accepted or not, the goal does
      // not need them again.
      goal->unnamed = is_zero(message.goal().server_id().uuid());
      goal->request = to_plan_request(std::move(message.goal()), options_.limits);
    } catch (const std::exception& error) {
      return reject(error.what());
    }
    if (queued_.size() >= options_.max_queued) {
      return reject("the queue is full: " + std::to_string(queued_.size()) +
                    " goals are waiting (--max-queued " + std::to_string(options_.max_queued) +
                    ")");
    }
    goal->id = id;
    goal->client_id = client_id;
    goal->sender = incoming.sender;
    goal->stamp = now_stamp();
    goal->via_ros = incoming.ros_reply_to.has_value();
    goals_[id] = goal;
    queued_.push_back(goal);
    publish_goal_event(id, client_id, true, "");
    if (incoming.ros_reply_to) reply_send_goal(*incoming.ros_reply_to, true, goal->stamp);
    publish_status_locked();
    publish_state_locked();
    log("goal " + name + " accepted: " + describe(goal->request));
    work_available_.notify_one();
  }

  /// The one server that answers a cancel naming no server when no server holds its goals: the
  /// lowest id among the live servers.
  bool default_replier_locked() const {
    for (const auto& server : fleet_locked())
      if (server.server_id().uuid() < id_) return false;
    return true;
  }

  /// With DDS-Security, a cancel reaches only the goals that its sender submitted (its
  /// authenticated participant): to it, others' goals are unknown, so a zero cancel request
  /// cancels all of its own goals and nothing else. Unsecured, anyone may cancel any goal.
  bool may_cancel_locked(const Goal& goal, const Uuid& sender) const {
    return !participant_->secured() || goal.sender == sender;
  }

  void handle_cancel_locked(const wire::CancelRequest_& request, const Uuid& sender) {
    const Uuid named = request.server_id().uuid();
    if (!is_zero(named) && named != id_) return;  // for another server
    wire::CancelReply_ reply;
    reply.request_id(request.request_id());
    reply.server_id().uuid(id_);
    const Uuid goal_id = request.goal_id().uuid();
    const Uuid client_id = request.client_id().uuid();
    std::vector<std::shared_ptr<Goal>> targets;
    reply.return_code(kCancelErrorNone);
    bool known = false;
    if (!is_zero(goal_id)) {
      const auto shadow = shadows_.find(goal_id);
      if (shadow != shadows_.end() &&
          (!participant_->secured() || shadow->second.goal.sender == sender)) {
        held_elsewhere_[goal_id] = Clock::now();
        shadows_.erase(shadow);  // its owner cancels it
      }
      const auto found = goals_.find(goal_id);
      if (found == goals_.end() || !may_cancel_locked(*found->second, sender)) {
        reply.return_code(kCancelErrorUnknownGoal);
      } else if (found->second->terminal) {
        known = true;
        reply.return_code(kCancelErrorGoalTerminated);
      } else {
        targets.push_back(found->second);
      }
    } else {
      for (auto& [id, goal] : goals_) {
        if (!goal->terminal && (is_zero(client_id) || goal->client_id == client_id) &&
            may_cancel_locked(*goal, sender)) {
          targets.push_back(goal);
        }
      }
      if (targets.empty()) reply.return_code(kCancelErrorRejected);  // as rclcpp: nothing to cancel
    }
    // Servers that hold none of the goals stay silent, but for one, so that a cancel of
    // nothing still gets its answer.
    if (targets.empty() && !known && is_zero(named) && !default_replier_locked()) return;
    for (const auto& goal : targets) {
      GoalInfo_ info;
      info.goal_id().uuid(goal->id);
      info.stamp(goal->stamp);
      reply.goals_canceling().push_back(info);
      cancel_goal_locked(goal, "canceled on request");
    }
    cancel_reply_writer_->write(&reply);
    log("cancel request " + to_string(request.request_id().uuid()) + ": " +
        std::to_string(targets.size()) + " goals canceling, code " +
        std::to_string(reply.return_code()));
  }

  // --- the ROS 2 action protocol (docs/ros2.md) -----------------------------------------------

  /// The three services' readers and reply writers, and the node announcement that lists every
  /// endpoint of this participant. A secured participant whose permissions leave out ROS 2's
  /// topics serves graspga's keyed topics only.
  void serve_ros_protocol() {
    using namespace graspga_interfaces::action::dds_;
    const RosActionServices services = ros_action_services(options_.action_name);
    try {
      auto reply_writer = [&](auto topic, RosReplyWriter& replies) {
        fdds::DataWriter* writer = participant_->writer(topic, ros_service_writer_qos(), &replies);
        replies.attach(writer);
        return writer;
      };
      std::vector<eprosima::fastrtps::rtps::GUID_t> readers, writers;
      readers.push_back(guid_of(participant_->reader(
          participant_->topic<PlanGrasps_SendGoal_Request_PubSubType>(services.send_goal.request),
          ros_service_reader_qos(), &ros_goal_listener_)));
      writers.push_back(guid_of(reply_writer(
          participant_->topic<PlanGrasps_SendGoal_Response_PubSubType>(services.send_goal.reply),
          send_goal_replies_)));
      readers.push_back(guid_of(participant_->reader(
          participant_->topic<action_msgs::srv::dds_::CancelGoal_Request_PubSubType>(
              services.cancel_goal.request),
          ros_service_reader_qos(), &ros_cancel_listener_)));
      writers.push_back(guid_of(
          reply_writer(participant_->topic<action_msgs::srv::dds_::CancelGoal_Response_PubSubType>(
                           services.cancel_goal.reply),
                       cancel_goal_replies_)));
      readers.push_back(guid_of(participant_->reader(
          participant_->topic<PlanGrasps_GetResult_Request_PubSubType>(services.get_result.request),
          ros_service_reader_qos(), &ros_result_listener_)));
      writers.push_back(guid_of(reply_writer(
          participant_->topic<PlanGrasps_GetResult_Response_PubSubType>(services.get_result.reply),
          get_result_replies_)));
      // The action's two topics are graspga's own feedback and status writers.
      writers.push_back(guid_of(feedback_writer_));
      writers.push_back(guid_of(status_writer_));
      ros_node_ = std::make_unique<RosNodeAnnouncer>(
          *participant_, options_.ros_graph, options_.ros_node_namespace, options_.ros_node_name);
      ros_node_->publish(readers, writers);
    } catch (const SecurityError& error) {
      log(std::string("ROS 2 action protocol off: ") + error.what());
    }
  }

  void wake_control_loop() {
    {
      std::lock_guard<std::mutex> inbox_lock(inbox_mutex_);
      state_wake_ = true;
    }
    inbox_changed_.notify_all();
  }

  void reply_send_goal(const RosRequestId& to, bool accepted, const Stamp& stamp) {
    graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Response_ reply;
    reply.accepted(accepted);
    reply.stamp(stamp);
    send_goal_replies_.send(reply, to);
  }

  /// Replies whose client's reply reader matched since; those that waited 5 s are dropped, as
  /// rmw_fastrtps's server gives up ("client will not receive response").
  void flush_ros_replies_locked() {
    int dropped = 0;
    for (RosReplyWriter* replies :
         {&send_goal_replies_, &cancel_goal_replies_, &get_result_replies_}) {  // fmt: keep
      dropped += replies->flush();
    }
    if (dropped > 0) {
      log(std::to_string(dropped) +
          " ROS 2 service replies dropped: their client's reply reader never matched in 5 s");
    }
    // get_result requests for goals that no server here or elsewhere holds any more.
    for (auto it = result_waiters_.begin(); it != result_waiters_.end();) {
      const bool held = goals_.count(it->first) || shadows_.count(it->first) ||
                        listed_by_another_server_locked(it->first);
      it = held ? std::next(it) : result_waiters_.erase(it);
    }
  }

  /// True if another server holds the goal, or held it until it ended: that server answers
  /// ROS 2 about it.
  bool listed_by_another_server_locked(const Uuid& goal_id) const {
    if (held_elsewhere_.count(goal_id)) return true;
    for (const auto& server : fleet_locked()) {
      if (server.server_id().uuid() == id_) continue;
      if (listed_goals(server).count(goal_id)) return true;
    }
    return false;
  }

  /// get_result: a finished goal's result at once; an unfinished one's when it ends. A goal no
  /// server holds is STATUS_UNKNOWN with an empty result (rclcpp's answer), from one server.
  void handle_ros_result_locked(const Uuid& goal_id, const RosRequestId& to) {
    const auto found = goals_.find(goal_id);
    if (found != goals_.end()) {
      if (found->second->terminal) {
        reply_result_locked(*found->second, to);
      } else {
        result_waiters_[goal_id].push_back(to);
      }
      return;
    }
    if (held_elsewhere_.count(goal_id)) return;  // its server answers
    if (shadows_.count(goal_id) || listed_by_another_server_locked(goal_id)) {
      result_waiters_[goal_id].push_back(to);  // its server answers; kept for a take-over
      return;
    }
    if (!default_replier_locked()) return;
    RosResultResponse reply;
    reply.status(kStatusUnknown);
    get_result_replies_.send(reply, to);
  }

  void reply_result_locked(const Goal& goal, const RosRequestId& to) {
    RosResultResponse reply;
    reply.status(goal.status);
    if (goal.result) {
      reply.result(goal.result->result());
    } else {
      reply.result().message("the result is on " + topics_.result +
                             " (graspga's keyed contract): the goal came from a graspga client");
    }
    get_result_replies_.send(reply, to);
  }

  /// cancel_goal as rcl_action_process_cancel_request decides it: an id and no stamp, that
  /// goal (ERROR_UNKNOWN_GOAL_ID if unknown, ERROR_GOAL_TERMINATED if not cancelable); else
  /// every cancelable goal accepted at or before the stamp (a zero stamp: all), plus the named
  /// one. Cancelable: accepted or executing. With several servers, the goal's server answers
  /// for one goal, and each server holding goals for many (the client keeps the first reply).
  void handle_ros_cancel_locked(const IncomingRosCancel& incoming) {
    const auto& info = incoming.request.goal_info();
    const Uuid goal_id = info.goal_id().uuid();
    const bool by_id = !is_zero(goal_id);
    const bool by_stamp = info.stamp().sec() != 0 || info.stamp().nanosec() != 0;
    const auto cancelable = [&](const Goal& goal) {
      return !goal.terminal && goal.status != kStatusCanceling &&
             may_cancel_locked(goal, incoming.sender);
    };
    RosCancelResponse reply;
    reply.return_code(kCancelErrorNone);
    std::vector<std::shared_ptr<Goal>> targets;
    bool answer = true;
    if (by_id && !by_stamp) {
      const auto found = goals_.find(goal_id);
      if (found == goals_.end() || !may_cancel_locked(*found->second, incoming.sender)) {
        reply.return_code(kCancelErrorUnknownGoal);
        const auto shadow = shadows_.find(goal_id);
        answer = shadow == shadows_.end() && !listed_by_another_server_locked(goal_id) &&
                 default_replier_locked();
      } else if (!cancelable(*found->second)) {
        reply.return_code(kCancelErrorGoalTerminated);
      } else {
        targets.push_back(found->second);
      }
    } else {
      for (auto& [id, goal] : goals_) {
        const bool in_time = !by_stamp || stamp_before_or_at(goal->stamp, info.stamp());
        if (cancelable(*goal) && (in_time || (by_id && id == goal_id))) targets.push_back(goal);
      }
      answer = !targets.empty() || default_replier_locked();
    }
    if (!answer) return;
    for (const auto& goal : targets) {
      GoalInfo_ canceling;
      canceling.goal_id().uuid(goal->id);
      canceling.stamp(goal->stamp);
      reply.goals_canceling().push_back(canceling);
      cancel_goal_locked(goal, "canceled on request");
    }
    cancel_goal_replies_.send(reply, incoming.reply_to);
    log("ROS 2 cancel_goal: " + std::to_string(targets.size()) + " goals canceling, code " +
        std::to_string(reply.return_code()));
  }

  /// A queued goal ends at once; a running one is flagged and ends within one generation.
  void cancel_goal_locked(const std::shared_ptr<Goal>& goal, const std::string& why) {
    if (goal->status == kStatusCanceling) return;
    const auto queued = std::find(queued_.begin(), queued_.end(), goal);
    if (queued != queued_.end()) {
      queued_.erase(queued);
      wire_action::PlanGrasps_ResultMessage_ result;
      result.goal_id().uuid(goal->id);
      result.status(kStatusCanceled);
      result.result().message(why + " before it started");
      finish_locked(goal, result);
      return;
    }
    goal->cancel_reason = why;
    goal->cancel_requested = true;
    goal->status = kStatusCanceling;
    publish_status_locked();
  }

  void finish_locked(const std::shared_ptr<Goal>& goal,
                     wire_action::PlanGrasps_ResultMessage_& result) {
    result.client_id().uuid(goal->client_id);
    result.server_id().uuid(id_);
    // Logged before the result goes out: a client that holds a result can always find the line
    // of the server that sent it, even when that server is killed the next instant.
    log("goal " + to_string(goal->id) + " " + status_name(result.status()) + ": " +
        result.result().message());
    write_result(writers_for_locked(goal->client_id).result, result);
    if (client_writers_.count(goal->client_id) || goal->via_ros) {
      // Kept while the client's own writer holds it, to move it if the client goes; and for
      // ROS 2's get_result until the result expires.
      goal->result = std::make_shared<wire_action::PlanGrasps_ResultMessage_>(result);
    }
    goal->status = result.status();
    goal->terminal = true;
    goal->finished = Clock::now();
    // The object is not needed any more, and a server holds finished goals for the result
    // expiry: of a 300-point goal, the points were half of what a finished goal kept.
    goal->request = PlanRequest{};
    publish_status_locked();
    publish_state_locked();
    if (auto waiting = result_waiters_.find(goal->id); waiting != result_waiters_.end()) {
      for (const auto& to : waiting->second) reply_result_locked(*goal, to);
      result_waiters_.erase(waiting);
    }
  }

  /// Writes a result as the first sample of its instance. The instance is registered first
  /// with a sample holding only the key, because Fast DDS 2.9 keeps a copy of the payload that
  /// creates an instance for as long as the instance lives: written straight away, every
  /// retained result was held twice.
  static void write_result(fdds::DataWriter* writer,
                           wire_action::PlanGrasps_ResultMessage_& result) {
    wire_action::PlanGrasps_ResultMessage_ key;
    key.goal_id(result.goal_id());
    writer->register_instance(&key);
    writer->write(&result);
  }

  void publish_status_locked() {
    GoalStatusArray_ array;
    for (const auto& [id, goal] : goals_) {
      GoalStatus_ status;
      status.goal_info().goal_id().uuid(id);
      status.goal_info().stamp(goal->stamp);
      status.status(goal->status);
      array.status_list().push_back(status);
    }
    status_writer_->write(&array);
  }

  void expire_results_locked() {
    const auto now = Clock::now();
    const auto expiry = std::chrono::duration<double>(options_.result_expiry_s);
    // Beyond --max-results finished goals, the oldest go first (finish time, then id).
    std::vector<std::pair<Clock::time_point, Uuid>> finished;
    if (goals_.size() > options_.max_results) {
      for (const auto& [id, goal] : goals_)
        if (goal->terminal) finished.emplace_back(goal->finished, id);
    }
    std::set<Uuid> over_count;
    if (finished.size() > options_.max_results) {
      const std::size_t excess = finished.size() - options_.max_results;
      std::nth_element(finished.begin(), finished.begin() + static_cast<std::ptrdiff_t>(excess - 1),
                       finished.end());
      for (std::size_t k = 0; k < excess; ++k) over_count.insert(finished[k].second);
    }
    bool changed = false;
    for (auto it = goals_.begin(); it != goals_.end();) {
      const Goal& goal = *it->second;
      const bool expired = goal.terminal && now - goal.finished >= expiry;
      if (expired || over_count.count(goal.id) > 0) {
        const ClientWriters writers = writers_for_locked(goal.client_id);
        wire_action::PlanGrasps_ResultMessage_ key;
        key.goal_id().uuid(goal.id);
        writers.result->dispose(&key, fdds::HANDLE_NIL);
        writers.result->unregister_instance(&key, fdds::HANDLE_NIL);
        wire::GoalEvent_ event_key;
        event_key.goal_id().uuid(goal.id);
        writers.event->dispose(&event_key, fdds::HANDLE_NIL);
        writers.event->unregister_instance(&event_key, fdds::HANDLE_NIL);
        log("goal " + to_string(goal.id) + " result expired" +
            (expired ? std::string()
                     : " (more than " + std::to_string(options_.max_results) +
                           " finished goals kept)"));
        it = goals_.erase(it);
        changed = true;
      } else {
        ++it;
      }
    }
    // Shadows whose owner never listed them (it rejected them) are forgotten after the expiry,
    // and so are the goals other servers held.
    for (auto it = shadows_.begin(); it != shadows_.end();) {
      it = now - it->second.seen >= expiry ? shadows_.erase(it) : std::next(it);
    }
    for (auto it = held_elsewhere_.begin(); it != held_elsewhere_.end();) {
      it = now - it->second >= expiry ? held_elsewhere_.erase(it) : std::next(it);
    }
    if (changed) {
      publish_status_locked();
      for (auto it = gone_clients_.begin(); it != gone_clients_.end();) {
        const Uuid client = *it;
        const bool holds = std::any_of(goals_.begin(), goals_.end(), [&](const auto& goal) {
          return goal.second->client_id == client;
        });
        it = holds ? std::next(it) : gone_clients_.erase(it);
      }
    }
  }

  void shutdown_locked(std::unique_lock<std::mutex>& lock) {
    shutting_down_ = true;
    write_state_locked();  // accepting: false
    std::vector<std::string> peers;
    for (const auto& server : fleet_locked())
      if (server.server_id().uuid() != id_ && server.accepting())
        peers.push_back(to_string(server.server_id().uuid()));
    std::vector<std::shared_ptr<Goal>> open;
    for (auto& [id, goal] : goals_)
      if (!goal->terminal) open.push_back(goal);
    if (!peers.empty()) {
      log("shutting down: handing " + std::to_string(open.size()) + " goals over to " +
          std::to_string(peers.size()) + " other servers");
      for (auto& goal : open) withdraw_locked(goal, "handed over (this server is shutting down)");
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
        if (is_zero(goal->request.goal().server_id().uuid()) && !peers.empty()) continue;
        accept_locked(*goal);  // rejected: shutting down
      }
    }
    // Leaving: clients and peers see the instance disposed and move this server's goals.
    wire::ServerState_ key;
    key.server_id().uuid(id_);
    state_writer_->dispose(&key, fdds::HANDLE_NIL);
    lock.unlock();
    const eprosima::fastrtps::Duration_t bound(2, 0);
    result_writer_->wait_for_acknowledgments(bound);
    status_writer_->wait_for_acknowledgments(bound);
    goal_event_writer_->wait_for_acknowledgments(bound);
    state_writer_->wait_for_acknowledgments(bound);
    const auto clients_deadline = Clock::now() + std::chrono::seconds(2);  // all clients' writers
    for (auto& [client, writers] : client_writers_) {
      for (auto* writer : {writers.result, writers.event}) {
        const double left = std::chrono::duration<double>(clients_deadline - Clock::now()).count();
        if (left <= 0) break;
        writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(left));
      }
    }
    log("stopped");
    lock.lock();
  }

  // --- workers -----------------------------------------------------------------------------

  void work() {
    while (true) {
      std::shared_ptr<Goal> goal;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_available_.wait(lock, [this] { return workers_exit_ || !queued_.empty(); });
        if (queued_.empty()) return;
        goal = queued_.front();
        queued_.pop_front();
      }
      // graspga clients send their participant's GUID prefix as client id; others get no wait.
      FeedbackReaders::Prefix prefix = guid_prefix_of(goal->client_id);
      if (!is_zero(goal->client_id)) feedback_readers_.wait_for(prefix, std::chrono::seconds(2));
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (goal->terminal) continue;  // canceled or withdrawn while waiting
        goal->status = kStatusExecuting;
        publish_status_locked();
        publish_state_locked();
        log("goal " + to_string(goal->id) + " executing");
      }
      wire_action::PlanGrasps_ResultMessage_ result = execute(*goal);
      std::lock_guard<std::mutex> lock(mutex_);
      if (goal->withdrawn) continue;  // another server runs it
      finish_locked(goal, result);
    }
  }

  wire_action::PlanGrasps_ResultMessage_ execute(Goal& goal) {
    const auto start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    PlanRequest& request = goal.request;
    const PlanParameters& parameters = request.parameters;
    SearchParameters search = parameters.search;
    search.threads = 1;  // goals run in parallel on the --workers threads, one thread each
    wire_action::PlanGrasps_ResultMessage_ message;
    message.goal_id().uuid(goal.id);
    try {
      // The problem takes the points over (the goal drops them when it finishes anyway).
      PointSet points = std::move(request.points);
      if (!request.normals_given) points.normals = estimate_inward_normals(points.positions);
      const GraspProblem problem(std::move(points), parameters.contact_model);
      Random rng(search.seed);
      bool timed_out = false;
      wire_action::PlanGrasps_FeedbackMessage_ feedback;
      feedback.goal_id().uuid(goal.id);
      auto publish = [&](const GenerationReport& report) {
        feedback.feedback(make_feedback(report, problem.points(), elapsed()));
        feedback.feedback().stamp(now_stamp());
        feedback_writer_->write(&feedback);
      };
      const SearchResult result =
          goal.cancel_requested
              ? SearchResult{}
              : plan_search(
                    problem, search, parameters.hand, options_.evaluator, rng,
                    [&](const GenerationReport& report) {
                      bool go_on = true;
                      if (goal.cancel_requested) go_on = false;
                      if (parameters.time_limit_s > 0.0 && elapsed() >= parameters.time_limit_s) {
                        timed_out = true;
                        go_on = false;
                      }
                      if (report.generation % parameters.feedback_every == 0 ||
                          report.generation == search.generations || !go_on) {
                        publish(report);
                      }
                      return go_on;
                    });
      const RunRecord record = make_run_record(request.object_name, request.object_source, problem,
                                               parameters, result, elapsed());
      auto& out = message.result();
      out.frame_id(parameters.frame_id);
      out.unit(to_string(parameters.unit));
      for (const GraspRecord& grasp : record.grasps) out.grasps().push_back(to_wire_grasp(grasp));
      for (const GenerationReport& g : record.generations)
        out.generations().push_back(to_wire_stats(g));
      out.evaluations(record.evaluations);
      out.unique_force_closure(static_cast<std::uint32_t>(record.unique_force_closure));
      out.final_population_force_closure(
          static_cast<std::uint32_t>(record.final_population_force_closure));
      out.elapsed_s(record.elapsed_s);
      out.centroid({problem.frame().centroid.x(), problem.frame().centroid.y(),
                    problem.frame().centroid.z()});
      out.torque_scale(problem.frame().torque_scale);
      if (!request.normals_given) {
        const auto& n = problem.points().normals;
        out.estimated_normals(std::vector<double>(n.data(), n.data() + n.size()));
      }
      const std::string summary = std::to_string(record.unique_force_closure) +
                                  " unique force-closure grasps in " +
                                  std::to_string(record.evaluations) + " evaluations";
      if (goal.cancel_requested) {
        std::string reason;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          reason = goal.cancel_reason;
        }
        message.status(kStatusCanceled);
        out.message(reason + " after " + std::to_string(record.generations.size()) +
                    " generations: " + summary);
      } else if (timed_out) {
        message.status(kStatusAborted);
        out.message("time limit of " + std::to_string(parameters.time_limit_s) +
                    " s reached after " + std::to_string(record.generations.size()) +
                    " generations: " + summary);
      } else {
        message.status(kStatusSucceeded);
        out.message(summary);
      }
    } catch (const std::exception& error) {
      message.status(kStatusAborted);
      message.result().message(error.what());
      message.result().elapsed_s(elapsed());
    }
    return message;
  }

  ServerOptions options_;
  ActionTopics topics_;
  ParticipantLossListener participants_;
  std::unique_ptr<Participant> participant_;
  Uuid id_{};
  std::string host_;
  Stamp unnamed_since_;
  TakeListener<wire_action::PlanGrasps_SendGoal_Request_> goal_listener_;
  TakeListener<wire::CancelRequest_> cancel_listener_;
  ServerDirectory directory_;
  TakeListener<wire_action::PlanGrasps_SendGoal_Request_> ros_goal_listener_;
  TakeListener<RosCancelRequest> ros_cancel_listener_;
  TakeListener<RosResultRequest> ros_result_listener_;
  RosReplyWriter send_goal_replies_;
  RosReplyWriter cancel_goal_replies_;
  RosReplyWriter get_result_replies_;
  std::unique_ptr<RosNodeAnnouncer> ros_node_;
  /// get_result requests for goals not finished here yet, by goal id.
  std::map<Uuid, std::vector<RosRequestId>> result_waiters_;
  /// Goals this server received that another server holds or held (named for it, taken by it,
  /// or run by it after a race), until the result expiry: that server answers ROS 2 about them.
  std::map<Uuid, Clock::time_point> held_elsewhere_;
  FeedbackReaders feedback_readers_;
  fdds::DataWriter* goal_event_writer_ = nullptr;
  fdds::DataWriter* cancel_reply_writer_ = nullptr;
  fdds::DataWriter* feedback_writer_ = nullptr;
  fdds::DataWriter* status_writer_ = nullptr;
  fdds::DataWriter* result_writer_ = nullptr;
  fdds::DataWriter* state_writer_ = nullptr;

  std::mutex mutex_;          ///< Everything below but the inbox.
  std::mutex inbox_mutex_;    ///< The inbox, stop_requested_ and state_wake_ only.
  bool state_dirty_ = false;  ///< The state changed since it was last written.
  bool state_wake_ = false;   ///< Wakes the control loop to write the state.
  std::condition_variable inbox_changed_;
  std::condition_variable work_available_;
  std::deque<Incoming> inbox_;
  std::map<Uuid, std::shared_ptr<Goal>> goals_;
  std::map<Uuid, Shadow> shadows_;
  std::vector<IncomingGoal> deferred_;
  std::set<Uuid> peers_;  ///< The other servers this one knows of (for its log).
  std::map<Uuid, ClientWriters> client_writers_;
  std::set<Uuid> gone_clients_;  ///< Clients whose participant was lost: shared writers.  ///<
                                 ///< Unnamed goals that came before unnamed_since_.
  std::deque<std::shared_ptr<Goal>> queued_;
  std::vector<std::thread> workers_;
  bool stop_requested_ = false;
  bool shutting_down_ = false;
  bool workers_exit_ = false;
};

GraspServer::GraspServer(ServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
GraspServer::~GraspServer() = default;
void GraspServer::run() { impl_->run(); }
void GraspServer::stop() { impl_->stop(); }

}  // namespace graspga::dds
