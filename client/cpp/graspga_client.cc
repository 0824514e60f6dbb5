#include "graspga_client.h"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "action_msgsPubSubTypes.h"
#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/fleet.h"
#include "protocol/participant.h"
#include "protocol/status.h"
#include "protocol/take_listener.h"

namespace graspga::client {

namespace fdds = eprosima::fastdds::dds;
namespace wire = ::graspga_interfaces::msg::dds_;
namespace wire_action = ::graspga_interfaces::action::dds_;
using Clock = std::chrono::steady_clock;

struct GoalHandle::State {
  std::optional<Uuid> submitter;  ///< This client's id for goals it submitted; empty if attached.
  std::mutex mutex;
  std::condition_variable changed;
  Acceptance acceptance = Acceptance::kPending;
  std::string reason;
  std::deque<Feedback> feedback;
  std::function<void(const Feedback&)> callback;
  std::optional<ResultMessage> result;
  std::int8_t status = dds::kStatusUnknown;
  /// Kept for failover; immutable once shared, so it is published without a copy (a
  /// 10^6-point goal is 48 MB) and without the lock.
  std::shared_ptr<const wire_action::PlanGrasps_SendGoal_Request_> request;
  Uuid server{};         ///< Named in the request, then the one that accepted.
  bool unnamed = false;  ///< Sent naming no server: the servers, not this client, move it.
  std::optional<Uuid> taken_over_by;  ///< Unnamed: another server accepted it; not yet told.
  bool stranded = false;  ///< Its server was lost and no other one was there to take it.
  std::vector<Failover> failovers;
  Clock::time_point submitted = Clock::now();
  dds::Stamp sent{};  ///< When the request was last written (wall clock, as servers stamp it).
};

namespace {

/// Counts matched remote readers of a writer.
class WriterMatchListener final : public fdds::DataWriterListener {
 public:
  explicit WriterMatchListener(std::function<void(int)> on_matched)
      : on_matched_(std::move(on_matched)) {}
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    on_matched_(status.current_count);
  }

 private:
  std::function<void(int)> on_matched_;
};

}  // namespace

class Client::Impl {
 public:
  Impl(int domain, const std::string& action_name, const dds::ParticipantOptions& options)
      : domain_(domain),
        action_name_(action_name),
        participant_options_(options),
        topics_(dds::action_topics(action_name)),
        participant_(std::make_unique<dds::Participant>(domain, "graspga_client", options)),
        // The goal-event and result readers match a server's writers for this client's
        // partition, made at its first goal: they do not say whether a server is there.
        event_listener_([this](wire::GoalEvent_&& e) { on_event(std::move(e)); }),
        feedback_listener_(
            [this](wire_action::PlanGrasps_FeedbackMessage_&& f) { on_feedback(std::move(f)); },
            matched(kFeedback)),
        status_listener_([this](action_msgs::msg::dds_::GoalStatusArray_&& s) { on_status(s); },
                         matched(kStatus)),
        result_listener_(
            [this](wire_action::PlanGrasps_ResultMessage_&& r) { on_result(std::move(r)); }),
        cancel_reply_listener_([this](wire::CancelReply_&& r) { on_cancel_reply(std::move(r)); },
                               matched(kCancelReply)),
        goal_writer_listener_(matched(kGoalWriter)),
        cancel_writer_listener_(matched(kCancelWriter)),
        directory_([this](const dds::ServerDirectory::Change& change) { on_server(change); }) {
    using namespace wire_action;
    using namespace wire;
    goal_writer_ = participant_->writer(
        participant_->topic<PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
        dds::writer_qos(dds::TopicKind::kRequest), &goal_writer_listener_);
    cancel_writer_ =
        participant_->writer(participant_->topic<CancelRequest_PubSubType>(topics_.cancel),
                             dds::writer_qos(dds::TopicKind::kRequest), &cancel_writer_listener_);
    // This client's goals' events and results only: servers write them in its partition, so
    // what a new client receives does not grow with other clients' stored results.
    const std::vector<std::string> mine{
        dds::client_partition(dds::participant_id(participant_->guid_prefix()))};
    participant_->reader(participant_->topic<GoalEvent_PubSubType>(topics_.goal_event),
                         dds::reader_qos(dds::TopicKind::kEvent), &event_listener_, mine);
    participant_->reader(
        participant_->topic<PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
        dds::reader_qos(dds::TopicKind::kFeedback), &feedback_listener_);
    participant_->reader(
        participant_->topic<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(topics_.status),
        dds::reader_qos(dds::TopicKind::kStatus), &status_listener_);
    participant_->reader(participant_->topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
                         dds::reader_qos(dds::TopicKind::kResult), &result_listener_, mine);
    participant_->reader(participant_->topic<CancelReply_PubSubType>(topics_.cancel_reply),
                         dds::reader_qos(dds::TopicKind::kEvent), &cancel_reply_listener_);
    participant_->reader(participant_->topic<ServerState_PubSubType>(topics_.servers),
                         dds::reader_qos(dds::TopicKind::kEvent), &directory_);
    dispatcher_ = std::thread([this] { dispatch(); });
    // Once everything it reaches exists; discovery only (no status: data goes to the readers).
    participant_->get()->set_listener(&participants_, fdds::StatusMask::none());
  }

  ~Impl() {
    // Entities first: deleting them waits for callbacks in flight, which use the listeners and
    // the state below.
    {
      std::lock_guard<std::mutex> lock(attach_mutex_);
      attach_participant_.reset();
    }
    participant_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    dispatcher_.join();
  }

  bool wait_for_server(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    // Every server has one status writer: wait (a little) until each of those has advertised
    // itself, so that the first goal already chooses among all of them. A server slow to send
    // its state (e.g. stalled by a dead peer's shared-memory port) is still available: a goal
    // sent before its state arrives names no server, and the servers agree on one.
    const auto start = Clock::now();
    if (!changed_.wait_for(lock, timeout, [this] { return all_matched_locked(); })) return false;
    const auto left =
        timeout - std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
    changed_.wait_for(lock, std::min<Clock::duration>(left, std::chrono::seconds(1)), [this] {
      return directory_.servers().size() >= static_cast<std::size_t>(matched_[kStatus]);
    });
    return true;
  }

  std::vector<wire::ServerState_> servers() const { return directory_.servers(); }

  /// Starts reading every client's goal events and results, for attached goals (whoever
  /// submitted them), on a second participant of this client: readers made on the first one
  /// once it had a reader of its own partition on the same topic missed results (Fast DDS 2.9).
  /// Call from a user thread (it creates entities).
  void follow_all_goals() {
    std::lock_guard<std::mutex> lock(attach_mutex_);
    if (attach_participant_) return;
    attach_participant_ =
        std::make_unique<dds::Participant>(domain_, "graspga_client_attach", participant_options_);
    const std::vector<std::string> every{"", dds::kEveryClientPartition};
    attach_participant_->reader(
        attach_participant_->topic<wire::GoalEvent_PubSubType>(topics_.goal_event),
        dds::reader_qos(dds::TopicKind::kEvent), &attached_event_listener_, every);
    attach_participant_->reader(
        attach_participant_->topic<wire_action::PlanGrasps_ResultMessage_PubSubType>(
            topics_.result),
        dds::reader_qos(dds::TopicKind::kResult), &attached_result_listener_, every);
  }

  /// Names the server for a goal (unless it names one already), remembers the request for a
  /// failover, and publishes it.
  void submit(const std::shared_ptr<GoalHandle::State>& state,
              wire_action::PlanGrasps_SendGoal_Request_&& request, bool name_server) {
    if (name_server && dds::is_zero(request.goal().server_id().uuid())) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (auto server = pick_locked(request.goal_id().uuid())) {
        request.goal().server_id().uuid(*server);
      }
    }
    const auto kept =
        std::make_shared<const wire_action::PlanGrasps_SendGoal_Request_>(std::move(request));
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      state->server = kept->goal().server_id().uuid();
      state->unnamed = dds::is_zero(state->server);
      state->request = kept;
      state->sent = dds::now_stamp();
    }
    publish_goal(*kept);
  }

  /// Drops the states of goals that have ended and that no handle refers to any more: nothing
  /// can read them, and a long-lived client kept each one (its result and any feedback no one
  /// took) for ever.
  void forget_ended_locked() {
    for (auto it = states_.begin(); it != states_.end();) {
      const auto& state = it->second;
      bool ended = false;
      if (state.use_count() == 1) {  // only this map holds it; handles and queued callbacks don't
        std::lock_guard<std::mutex> goal_lock(state->mutex);
        ended = state->result.has_value() || state->acceptance == Acceptance::kRejected;
      }
      it = ended ? states_.erase(it) : std::next(it);
    }
  }

  std::size_t tracked_goals() {
    std::lock_guard<std::mutex> lock(mutex_);
    forget_ended_locked();
    return states_.size();
  }

  bool server_available() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return all_matched_locked();
  }

  std::shared_ptr<GoalHandle::State> track(const Uuid& id, std::optional<Uuid> submitter) {
    std::lock_guard<std::mutex> lock(mutex_);
    forget_ended_locked();
    auto& state = states_[id];
    if (!state) state = std::make_shared<GoalHandle::State>();
    state->submitter = submitter;
    // Anything that arrived before anyone asked (a late joiner's transient-local history).
    if (auto event = orphan_events_.find(id); event != orphan_events_.end()) {
      apply_event(*state, event->second);
      orphan_events_.erase(event);
    }
    if (auto result = orphan_results_.find(id); result != orphan_results_.end()) {
      // A result here before this client submitted the goal is another goal's (a duplicate id).
      if (!submitter) {
        std::lock_guard<std::mutex> goal_lock(state->mutex);
        state->result = std::move(result->second);
        state->acceptance = Acceptance::kAccepted;
      }
      orphan_results_.erase(result);
    }
    return state;
  }

  void publish_goal(const wire_action::PlanGrasps_SendGoal_Request_& request) {
    // DataWriter::write takes void* but only serializes the sample.
    if (!goal_writer_->write(const_cast<wire_action::PlanGrasps_SendGoal_Request_*>(&request))) {
      throw std::runtime_error("cannot publish the goal on " + topics_.goal);
    }
  }

  /// Sends a cancel to `server` (zero: every server) and waits for a reply from each of
  /// `repliers` (at least one reply if empty), merging them.
  CancelOutcome cancel(const Uuid& goal_id, const Uuid& client_id, const Uuid& server,
                       std::set<Uuid> repliers, std::chrono::milliseconds timeout) {
    wire::CancelRequest_ request;
    const Uuid request_id = dds::make_uuid();
    request.request_id().uuid(request_id);
    request.goal_id().uuid(goal_id);
    request.client_id().uuid(client_id);
    request.server_id().uuid(server);
    std::unique_lock<std::mutex> lock(mutex_);
    pending_cancels_[request_id] = {};
    lock.unlock();
    cancel_writer_->write(&request);
    lock.lock();
    auto answered = [&] {
      const auto& replies = pending_cancels_[request_id];
      if (repliers.empty()) return !replies.empty();
      for (const Uuid& replier : repliers)
        if (!replies.count(replier)) return false;
      return true;
    };
    changed_.wait_for(lock, timeout, answered);
    CancelOutcome outcome;
    for (const auto& [replier, reply] : pending_cancels_[request_id]) {
      // Any server that cancels something makes it a success; else the first code stands.
      if (outcome.return_code == -1 || reply.return_code == dds::kCancelErrorNone)
        outcome.return_code = reply.return_code;
      outcome.goals_canceling.insert(outcome.goals_canceling.end(), reply.goals_canceling.begin(),
                                     reply.goals_canceling.end());
    }
    pending_cancels_.erase(request_id);
    return outcome;
  }

  /// Throws ServerLost if a server had been matched and none is any more. Lock-free, so that
  /// waits holding a goal's lock may call it.
  void check_server() const {
    if (server_lost_) {
      throw ServerLost("lost the graspga server (action " + action_name_ + ", domain " +
                       std::to_string(domain_) + "): it stopped or is unreachable");
    }
  }

  std::array<std::uint8_t, 12> guid_prefix() const { return participant_->guid_prefix(); }

  /// The servers that hold this client's unfinished goals (who answers a cancel of them all).
  std::set<Uuid> servers_holding_goals() {
    std::set<Uuid> servers;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, state] : states_) {
      std::lock_guard<std::mutex> goal_lock(state->mutex);
      if (state->submitter && !state->result && !dds::is_zero(state->server))
        servers.insert(state->server);
    }
    return servers;
  }

  std::mutex& mutex() { return mutex_; }
  std::condition_variable& changed() { return changed_; }

  void queue_callback(const std::shared_ptr<GoalHandle::State>& state) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      callback_queue_.push_back(state);
    }
    changed_.notify_all();
  }

 private:
  enum Endpoint { kFeedback, kStatus, kCancelReply, kGoalWriter, kCancelWriter, kEndpoints };

  /// The server to name for a goal: most free capacity, counting this client's unfinished goals
  /// that a server's state does not list yet. Call with mutex_ held.
  std::optional<Uuid> pick_locked(const Uuid& goal_id) {
    // A goal of this client that its server's last state does not list yet (not answered, or
    // answered with the state still on its way) is counted on top of that state.
    const auto servers = directory_.servers();
    std::map<Uuid, std::set<Uuid>> listed;
    for (const auto& server : servers)
      listed[server.server_id().uuid()] = dds::listed_goals(server);
    std::map<Uuid, int> pending;
    for (auto& [id, state] : states_) {
      std::lock_guard<std::mutex> goal_lock(state->mutex);
      if (!state->submitter || state->result || state->acceptance == Acceptance::kRejected)
        continue;
      if (!listed[state->server].count(id)) ++pending[state->server];
    }
    return dds::pick_server(servers, pending, goal_id);
  }

  /// A participant is lost. The directory reports the servers it has heard from; one it has
  /// not (its state had not arrived, so this client's goal named no server) may still have
  /// accepted a goal of this client: it is reported here, by id.
  void on_participant_lost(const Uuid& id) {
    if (directory_.find(id)) return;
    dds::ServerDirectory::Change change;
    change.alive = false;
    change.state.server_id().uuid(id);
    on_server(change);
  }

  void on_server(const dds::ServerDirectory::Change& change) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      server_changes_.push_back(change);
    }
    changed_.notify_all();
  }

  /// Moves the unfinished goals of a lost server to others, and stranded goals to a server
  /// that appeared. Runs on the dispatcher thread.
  void handle_server_change(const dds::ServerDirectory::Change& change) {
    const Uuid server = change.state.server_id().uuid();
    std::vector<std::shared_ptr<GoalHandle::State>> moving;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [id, state] : states_) {
        std::lock_guard<std::mutex> goal_lock(state->mutex);
        if (!change.alive && state->unnamed && state->server == server && state->taken_over_by) {
          record_failover(*state, *state->taken_over_by);
        }
        if (!state->submitter || state->result || !state->request ||
            state->acceptance == Acceptance::kRejected)
          continue;
        // A goal that names no server is the servers' to move, unless none of those left was
        // there to hear it (all joined after it was sent: a restarted server): then this client
        // moves it, naming one.
        if (state->unnamed &&
            !(change.alive ? state->stranded
                           : state->server == server && !heard_by_a_server(*state)))
          continue;
        if (change.alive ? state->stranded : state->server == server) moving.push_back(state);
      }
    }
    for (auto& state : moving) {
      std::optional<Uuid> target;
      std::shared_ptr<wire_action::PlanGrasps_SendGoal_Request_> request;
      {
        std::lock_guard<std::mutex> goal_lock(state->mutex);
        target = dds::pick_server(directory_.servers(), {}, state->request->goal_id().uuid());
        state->stranded = !target;
        if (!target) continue;
        record_failover(*state, *target);
        request = std::make_shared<wire_action::PlanGrasps_SendGoal_Request_>(*state->request);
        request->goal().server_id().uuid(*target);
        state->request = request;
        state->unnamed = false;
        state->sent = dds::now_stamp();
      }
      publish_goal(*request);
      state->changed.notify_all();
    }
  }

  /// True if a live server took goals naming no server when `state`'s request was sent, so
  /// holds it and takes it over if its owner is lost (docs/dds-contract.md, "Many servers").
  bool heard_by_a_server(const GoalHandle::State& state) const {
    for (const auto& server : directory_.servers()) {
      if (server.accepting() && dds::stamp_before_or_at(server.unnamed_since(), state.sent))
        return true;
    }
    return false;
  }

  std::function<void(int)> matched(Endpoint endpoint) {
    return [this, endpoint](int count) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        matched_[endpoint] = count;
        if (all_matched_locked()) ever_matched_ = true;
        server_lost_ = ever_matched_ && matched_[kStatus] == 0;
      }
      changed_.notify_all();
      notify_all_goals();
    };
  }

  bool all_matched_locked() const {
    for (int count : matched_)
      if (count <= 0) return false;
    return true;
  }

  void notify_all_goals() {
    std::vector<std::shared_ptr<GoalHandle::State>> states;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [id, state] : states_) states.push_back(state);
    }
    for (auto& state : states) {
      { std::lock_guard<std::mutex> lock(state->mutex); }
      state->changed.notify_all();
    }
  }

  std::shared_ptr<GoalHandle::State> find(const Uuid& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = states_.find(id);
    return found == states_.end() ? nullptr : found->second;
  }

  void apply_event(GoalHandle::State& state, const wire::GoalEvent_& event) {
    std::lock_guard<std::mutex> lock(state.mutex);
    // Another client's goal with the same id (its acceptance, or the rejection of a duplicate).
    if (state.submitter && *state.submitter != event.client_id().uuid()) return;
    const Uuid server = event.server_id().uuid();
    if (state.acceptance == Acceptance::kAccepted) {
      if (state.result) return;
      if (event.accepted() && state.unnamed && !dds::is_zero(state.server) &&
          server != state.server) {
        // The servers moved a goal that names none off a lost server (which this client may
        // not have noticed yet: then the move is told when it does).
        if (directory_.find(state.server)) {
          state.taken_over_by = server;
        } else {
          record_failover(state, server);
        }
      } else if (!event.accepted() && !state.failovers.empty() && server == state.server) {
        // The server this client moved the goal to would not take it.
        ResultMessage result;
        result.goal_id(event.goal_id());
        result.status(dds::kStatusAborted);
        result.result().message("its server was lost, and server " + dds::to_string(server) +
                                " rejected it on failover: " + event.reason());
        state.result = std::move(result);
        state.status = dds::kStatusAborted;
      }
      return;
    }
    if (state.acceptance != Acceptance::kPending) return;
    if (event.accepted()) state.server = server;
    state.acceptance = event.accepted() ? Acceptance::kAccepted : Acceptance::kRejected;
    state.reason = event.reason();
  }

  static void record_failover(GoalHandle::State& state, const Uuid& to) {
    Failover failover;
    failover.from = state.server;
    failover.to = to;
    failover.lost_after_s = std::chrono::duration<double>(Clock::now() - state.submitted).count();
    state.failovers.push_back(failover);
    state.server = to;
    state.taken_over_by.reset();
  }

  void on_event(wire::GoalEvent_&& event) {
    const Uuid id = event.goal_id().uuid();
    auto state = find(id);
    if (!state) {
      std::lock_guard<std::mutex> lock(mutex_);
      orphan_events_[id] = std::move(event);
      return;
    }
    apply_event(*state, event);
    state->changed.notify_all();
  }

  void on_feedback(wire_action::PlanGrasps_FeedbackMessage_&& message) {
    auto state = find(message.goal_id().uuid());
    if (!state) return;  // another client's goal
    bool has_callback = false;
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      state->feedback.push_back(std::move(message.feedback()));
      has_callback = static_cast<bool>(state->callback);
    }
    state->changed.notify_all();
    if (has_callback) queue_callback(state);
  }

  void on_status(const action_msgs::msg::dds_::GoalStatusArray_& array) {
    for (const auto& status : array.status_list()) {
      auto state = find(status.goal_info().goal_id().uuid());
      if (!state) continue;
      {
        std::lock_guard<std::mutex> lock(state->mutex);
        state->status = status.status();
      }
      state->changed.notify_all();
    }
  }

  void on_result(wire_action::PlanGrasps_ResultMessage_&& result) {
    const Uuid id = result.goal_id().uuid();
    auto state = find(id);
    if (!state) {
      std::lock_guard<std::mutex> lock(mutex_);
      orphan_results_[id] = std::move(result);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      // Another client's goal with the same id.
      if (state->submitter && !dds::is_zero(result.client_id().uuid()) &&
          result.client_id().uuid() != *state->submitter)
        return;
      state->status = result.status();
      state->result = std::move(result);
      state->request.reset();  // kept for a failover only: a client keeps every goal's state
      if (!state->submitter && state->acceptance == Acceptance::kPending) {
        state->acceptance = Acceptance::kAccepted;  // an attached goal: the result proves it
      }
    }
    state->changed.notify_all();
  }

  void on_cancel_reply(wire::CancelReply_&& reply) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto pending = pending_cancels_.find(reply.request_id().uuid());
      if (pending == pending_cancels_.end()) return;  // another client's request
      CancelOutcome outcome;
      outcome.return_code = reply.return_code();
      for (const auto& info : reply.goals_canceling())
        outcome.goals_canceling.push_back(info.goal_id().uuid());
      pending->second[reply.server_id().uuid()] = outcome;
    }
    changed_.notify_all();
  }

  void dispatch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      changed_.wait(lock, [this] {
        return closing_ || !callback_queue_.empty() || !server_changes_.empty();
      });
      if (closing_) return;
      if (!server_changes_.empty()) {
        const auto change = std::move(server_changes_.front());
        server_changes_.pop_front();
        lock.unlock();
        handle_server_change(change);
        notify_all_goals();
        lock.lock();
        continue;
      }
      auto state = callback_queue_.front();
      callback_queue_.pop_front();
      lock.unlock();
      std::deque<Feedback> batch;
      std::function<void(const Feedback&)> callback;
      {
        std::lock_guard<std::mutex> goal_lock(state->mutex);
        batch.swap(state->feedback);
        callback = state->callback;
      }
      if (callback)
        for (const Feedback& f : batch) callback(f);
      lock.lock();
    }
  }

  int domain_;
  std::string action_name_;
  dds::ParticipantOptions participant_options_;
  dds::ActionTopics topics_;
  std::unique_ptr<dds::Participant> participant_;
  dds::ParticipantLossListener participants_{[this](const Uuid& id) { on_participant_lost(id); }};
  dds::TakeListener<wire::GoalEvent_> event_listener_;
  dds::TakeListener<wire_action::PlanGrasps_FeedbackMessage_> feedback_listener_;
  dds::TakeListener<action_msgs::msg::dds_::GoalStatusArray_> status_listener_;
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> result_listener_;
  dds::TakeListener<wire::CancelReply_> cancel_reply_listener_;
  WriterMatchListener goal_writer_listener_;
  WriterMatchListener cancel_writer_listener_;
  dds::ServerDirectory directory_;
  fdds::DataWriter* goal_writer_ = nullptr;
  fdds::DataWriter* cancel_writer_ = nullptr;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int matched_[kEndpoints] = {};
  bool ever_matched_ = false;
  std::atomic<bool> server_lost_{false};
  bool closing_ = false;
  std::map<Uuid, std::shared_ptr<GoalHandle::State>> states_;
  std::map<Uuid, wire::GoalEvent_> orphan_events_;
  std::map<Uuid, wire_action::PlanGrasps_ResultMessage_> orphan_results_;
  std::map<Uuid, std::map<Uuid, CancelOutcome>> pending_cancels_;  ///< Replies by server.
  std::deque<dds::ServerDirectory::Change> server_changes_;
  std::mutex attach_mutex_;
  std::unique_ptr<dds::Participant> attach_participant_;  ///< Made at the first attach.
  dds::TakeListener<wire::GoalEvent_> attached_event_listener_{
      [this](wire::GoalEvent_&& e) { on_event(std::move(e)); }};
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> attached_result_listener_{
      [this](wire_action::PlanGrasps_ResultMessage_&& r) { on_result(std::move(r)); }};
  std::deque<std::shared_ptr<GoalHandle::State>> callback_queue_;
  std::thread dispatcher_;
};

// --- Client --------------------------------------------------------------------------------

Client::Client(int domain, const std::string& action_name, const std::string& profile_file,
               const std::string& security_dir)
    : impl_(std::make_unique<Impl>(domain, action_name,
                                   dds::ParticipantOptions{profile_file, security_dir})) {
  const auto prefix = impl_->guid_prefix();
  std::copy(prefix.begin(), prefix.end(), client_id_.begin());
}

Client::~Client() = default;

bool Client::wait_for_server(std::chrono::milliseconds timeout) {
  return impl_->wait_for_server(timeout);
}

bool Client::server_available() const { return impl_->server_available(); }

std::vector<wire::ServerState_> Client::servers() const { return impl_->servers(); }

std::size_t Client::tracked_goals() const { return impl_->tracked_goals(); }

std::shared_ptr<GoalHandle> Client::submit(Goal goal, std::optional<Uuid> goal_id,
                                           bool name_server) {
  const Uuid id = goal_id.value_or(dds::make_uuid());
  auto state = impl_->track(id, client_id_);
  wire_action::PlanGrasps_SendGoal_Request_ request;
  request.goal_id().uuid(id);
  goal.client_id().uuid(client_id_);
  request.goal(std::move(goal));
  impl_->submit(state, std::move(request), name_server);
  return std::shared_ptr<GoalHandle>(new GoalHandle(*this, id, state));
}

std::shared_ptr<GoalHandle> Client::attach(const Uuid& goal_id) {
  auto state = impl_->track(goal_id, std::nullopt);
  impl_->follow_all_goals();
  return std::shared_ptr<GoalHandle>(new GoalHandle(*this, goal_id, state));
}

CancelOutcome Client::cancel_all(std::chrono::milliseconds timeout) {
  return impl_->cancel(Uuid{}, client_id_, Uuid{}, impl_->servers_holding_goals(), timeout);
}

// --- GoalHandle ----------------------------------------------------------------------------

namespace {

/// Waits on a goal's state until `ready`, the timeout, or the server is lost (checked every
/// 100 ms so a lost server ends the wait within the DDS lease plus 100 ms).
template <typename Ready>
bool wait_on(Client::Impl& client, GoalHandle::State& state, std::unique_lock<std::mutex>& lock,
             std::chrono::milliseconds timeout, Ready ready) {
  const auto deadline = Clock::now() + timeout;
  while (!ready()) {
    { client.check_server(); }
    const auto now = Clock::now();
    if (now >= deadline) return false;
    state.changed.wait_for(
        lock, std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(100)));
  }
  return true;
}

}  // namespace

Acceptance GoalHandle::wait_accepted(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(state_->mutex);
  wait_on(*client_.impl_, *state_, lock, timeout,
          [&] { return state_->acceptance != Acceptance::kPending; });
  return state_->acceptance;
}

std::string GoalHandle::rejection_reason() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->acceptance == Acceptance::kRejected ? state_->reason : "";
}

std::optional<Feedback> GoalHandle::next_feedback(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(state_->mutex);
  auto ready = [&] {
    return !state_->feedback.empty() || state_->result.has_value() ||
           state_->acceptance == Acceptance::kRejected;
  };
  if (!state_->feedback.empty() || wait_on(*client_.impl_, *state_, lock, timeout, ready)) {
    if (!state_->feedback.empty()) {
      Feedback f = std::move(state_->feedback.front());
      state_->feedback.pop_front();
      return f;
    }
  }
  return std::nullopt;
}

void GoalHandle::on_feedback(std::function<void(const Feedback&)> callback) {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->callback = std::move(callback);
  }
  client_.impl_->queue_callback(state_);
}

std::optional<ResultMessage> GoalHandle::wait_result(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(state_->mutex);
  // The result may already be here even if the server is gone: look before checking.
  if (state_->result) return state_->result;
  wait_on(*client_.impl_, *state_, lock, timeout, [&] {
    return state_->result.has_value() || state_->acceptance == Acceptance::kRejected;
  });
  return state_->result;
}

std::int8_t GoalHandle::status() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->status;
}

Uuid GoalHandle::server_id() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->acceptance == Acceptance::kAccepted ? state_->server : Uuid{};
}

std::vector<Failover> GoalHandle::failovers() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->failovers;
}

CancelOutcome GoalHandle::cancel(std::chrono::milliseconds timeout) {
  // The goal and the cancel travel on different topics and may arrive in either order: a cancel
  // asked for before the acceptance is sent once the server has answered the goal.
  const auto start = Clock::now();
  if (wait_accepted(timeout / 2) == Acceptance::kRejected) {
    CancelOutcome outcome;
    outcome.return_code = dds::kCancelErrorRejected;
    return outcome;
  }
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(timeout - (Clock::now() - start));
  const Uuid server = server_id();
  std::set<Uuid> repliers;
  if (!dds::is_zero(server)) repliers.insert(server);
  return client_.impl_->cancel(id_, Uuid{}, server, repliers,
                               std::max(left, std::chrono::milliseconds(0)));
}

}  // namespace graspga::client
