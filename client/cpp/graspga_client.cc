#include "graspga_client.h"

#include <condition_variable>
#include <deque>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <thread>

#include "action_msgsPubSubTypes.h"
#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "protocol/take_listener.h"

namespace graspga::client {

namespace fdds = eprosima::fastdds::dds;
namespace wire = ::graspga::msg::dds_;
namespace wire_action = ::graspga::action::dds_;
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
  Impl(int domain, const std::string& action_name, const std::string& profile_file)
      : domain_(domain),
        action_name_(action_name),
        topics_(dds::action_topics(action_name)),
        participant_(std::make_unique<dds::Participant>(domain, "graspga_client", profile_file)),
        event_listener_([this](wire::GoalEvent_&& e) { on_event(std::move(e)); }, matched(kEvent)),
        feedback_listener_(
            [this](wire_action::PlanGrasps_FeedbackMessage_&& f) { on_feedback(std::move(f)); },
            matched(kFeedback)),
        status_listener_([this](action_msgs::msg::dds_::GoalStatusArray_&& s) { on_status(s); },
                         matched(kStatus)),
        result_listener_(
            [this](wire_action::PlanGrasps_ResultMessage_&& r) { on_result(std::move(r)); },
            matched(kResult)),
        cancel_reply_listener_([this](wire::CancelReply_&& r) { on_cancel_reply(std::move(r)); },
                               matched(kCancelReply)),
        goal_writer_listener_(matched(kGoalWriter)),
        cancel_writer_listener_(matched(kCancelWriter)) {
    using namespace wire_action;
    using namespace wire;
    goal_writer_ = participant_->writer(
        participant_->topic<PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
        dds::writer_qos(dds::TopicKind::kRequest), &goal_writer_listener_);
    cancel_writer_ =
        participant_->writer(participant_->topic<CancelRequest_PubSubType>(topics_.cancel),
                             dds::writer_qos(dds::TopicKind::kRequest), &cancel_writer_listener_);
    participant_->reader(participant_->topic<GoalEvent_PubSubType>(topics_.goal_event),
                         dds::reader_qos(dds::TopicKind::kEvent), &event_listener_);
    participant_->reader(
        participant_->topic<PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
        dds::reader_qos(dds::TopicKind::kFeedback), &feedback_listener_);
    participant_->reader(
        participant_->topic<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(topics_.status),
        dds::reader_qos(dds::TopicKind::kStatus), &status_listener_);
    participant_->reader(participant_->topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
                         dds::reader_qos(dds::TopicKind::kResult), &result_listener_);
    participant_->reader(participant_->topic<CancelReply_PubSubType>(topics_.cancel_reply),
                         dds::reader_qos(dds::TopicKind::kEvent), &cancel_reply_listener_);
    dispatcher_ = std::thread([this] { dispatch(); });
  }

  ~Impl() {
    // Entities first: deleting them waits for callbacks in flight, which use the listeners and
    // the state below.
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
    return changed_.wait_for(lock, timeout, [this] { return all_matched_locked(); });
  }

  bool server_available() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return all_matched_locked();
  }

  std::shared_ptr<GoalHandle::State> track(const Uuid& id, std::optional<Uuid> submitter) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& state = states_[id];
    if (!state) state = std::make_shared<GoalHandle::State>();
    state->submitter = submitter;
    // Anything that arrived before anyone asked (a late joiner's transient-local history).
    if (auto event = orphan_events_.find(id); event != orphan_events_.end()) {
      apply_event(*state, event->second);
      orphan_events_.erase(event);
    }
    if (auto result = orphan_results_.find(id); result != orphan_results_.end()) {
      std::lock_guard<std::mutex> goal_lock(state->mutex);
      state->result = std::move(result->second);
      state->acceptance = Acceptance::kAccepted;
      orphan_results_.erase(result);
    }
    return state;
  }

  void publish_goal(wire_action::PlanGrasps_SendGoal_Request_& request) {
    if (!goal_writer_->write(&request)) {
      throw std::runtime_error("cannot publish the goal on " + topics_.goal);
    }
  }

  CancelOutcome cancel(const Uuid& goal_id, const Uuid& client_id,
                       std::chrono::milliseconds timeout) {
    wire::CancelRequest_ request;
    const Uuid request_id = dds::make_uuid();
    request.request_id().uuid(request_id);
    request.goal_id().uuid(goal_id);
    request.client_id().uuid(client_id);
    std::unique_lock<std::mutex> lock(mutex_);
    pending_cancels_[request_id] = std::nullopt;
    lock.unlock();
    cancel_writer_->write(&request);
    lock.lock();
    changed_.wait_for(lock, timeout, [&] { return pending_cancels_[request_id].has_value(); });
    CancelOutcome outcome;
    if (auto& reply = pending_cancels_[request_id]) outcome = *reply;
    pending_cancels_.erase(request_id);
    return outcome;
  }

  /// Throws ServerLost if a server had been matched and no longer is. Call with mutex_ held.
  void check_server_locked() const {
    if (ever_matched_ && matched_[kStatus] == 0) {
      throw ServerLost("lost the graspga server (action " + action_name_ + ", domain " +
                       std::to_string(domain_) + "): it stopped or is unreachable");
    }
  }

  std::array<std::uint8_t, 12> guid_prefix() const { return participant_->guid_prefix(); }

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
  enum Endpoint {
    kEvent,
    kFeedback,
    kStatus,
    kResult,
    kCancelReply,
    kGoalWriter,
    kCancelWriter,
    kEndpoints
  };

  std::function<void(int)> matched(Endpoint endpoint) {
    return [this, endpoint](int count) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        matched_[endpoint] = count;
        if (all_matched_locked()) ever_matched_ = true;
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

  static void apply_event(GoalHandle::State& state, const wire::GoalEvent_& event) {
    std::lock_guard<std::mutex> lock(state.mutex);
    // Another client's goal with the same id (its acceptance, or the rejection of a duplicate).
    if (state.submitter && *state.submitter != event.client_id().uuid()) return;
    if (state.acceptance != Acceptance::kPending) return;
    state.acceptance = event.accepted() ? Acceptance::kAccepted : Acceptance::kRejected;
    state.reason = event.reason();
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
      state->status = result.status();
      state->result = std::move(result);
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
      pending->second = outcome;
    }
    changed_.notify_all();
  }

  void dispatch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      changed_.wait(lock, [this] { return closing_ || !callback_queue_.empty(); });
      if (closing_) return;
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
  dds::ActionTopics topics_;
  std::unique_ptr<dds::Participant> participant_;
  dds::TakeListener<wire::GoalEvent_> event_listener_;
  dds::TakeListener<wire_action::PlanGrasps_FeedbackMessage_> feedback_listener_;
  dds::TakeListener<action_msgs::msg::dds_::GoalStatusArray_> status_listener_;
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> result_listener_;
  dds::TakeListener<wire::CancelReply_> cancel_reply_listener_;
  WriterMatchListener goal_writer_listener_;
  WriterMatchListener cancel_writer_listener_;
  fdds::DataWriter* goal_writer_ = nullptr;
  fdds::DataWriter* cancel_writer_ = nullptr;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int matched_[kEndpoints] = {};
  bool ever_matched_ = false;
  bool closing_ = false;
  std::map<Uuid, std::shared_ptr<GoalHandle::State>> states_;
  std::map<Uuid, wire::GoalEvent_> orphan_events_;
  std::map<Uuid, wire_action::PlanGrasps_ResultMessage_> orphan_results_;
  std::map<Uuid, std::optional<CancelOutcome>> pending_cancels_;
  std::deque<std::shared_ptr<GoalHandle::State>> callback_queue_;
  std::thread dispatcher_;
};

// --- Client --------------------------------------------------------------------------------

Client::Client(int domain, const std::string& action_name, const std::string& profile_file)
    : impl_(std::make_unique<Impl>(domain, action_name, profile_file)) {
  const auto prefix = impl_->guid_prefix();
  std::copy(prefix.begin(), prefix.end(), client_id_.begin());
}

Client::~Client() = default;

bool Client::wait_for_server(std::chrono::milliseconds timeout) {
  return impl_->wait_for_server(timeout);
}

bool Client::server_available() const { return impl_->server_available(); }

std::shared_ptr<GoalHandle> Client::submit(Goal goal, std::optional<Uuid> goal_id) {
  const Uuid id = goal_id.value_or(dds::make_uuid());
  auto state = impl_->track(id, client_id_);
  wire_action::PlanGrasps_SendGoal_Request_ request;
  request.goal_id().uuid(id);
  goal.client_id().uuid(client_id_);
  request.goal(std::move(goal));
  impl_->publish_goal(request);
  return std::shared_ptr<GoalHandle>(new GoalHandle(*this, id, state));
}

std::shared_ptr<GoalHandle> Client::attach(const Uuid& goal_id) {
  return std::shared_ptr<GoalHandle>(
      new GoalHandle(*this, goal_id, impl_->track(goal_id, std::nullopt)));
}

CancelOutcome Client::cancel_all(std::chrono::milliseconds timeout) {
  return impl_->cancel(Uuid{}, client_id_, timeout);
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
    {
      std::lock_guard<std::mutex> client_lock(client.mutex());
      client.check_server_locked();
    }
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
  return client_.impl_->cancel(id_, Uuid{}, std::max(left, std::chrono::milliseconds(0)));
}

}  // namespace graspga::client
