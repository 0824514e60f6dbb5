#include "client_impl.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace graspga::client {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

double steady_now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
double wall_now() { return dds::seconds_of(dds::now_stamp()); }

Uuid writer_participant(const fdds::SampleInfo& info) {
  std::array<std::uint8_t, 12> prefix{};
  const auto& value = info.sample_identity.writer_guid().guidPrefix.value;
  std::copy(std::begin(value), std::end(value), prefix.begin());
  return dds::participant_id(prefix);
}

}  // namespace

Client::Impl::Impl(int domain, const std::string& action_name,
                   const dds::ParticipantOptions& options)
    : domain_(domain),
      action_name_(action_name),
      participant_options_(options),
      topics_(dds::action_topics(action_name)),
      participant_(std::make_unique<dds::Participant>(domain, "graspga_client", options)),
      // The goal-event and result readers match a server's writers for this client's
      // partition: they do not say whether a server is there, but wait_for_server() waits a
      // little for them, so that the first goal's answer need not wait for their discovery.
      event_listener_([this](wire::GoalEvent_&& e) { enqueue(std::move(e)); },
                      own_writers(own_event_writers_)),
      feedback_listener_([this](wire_action::PlanGrasps_FeedbackMessage_&& f,
                                const fdds::SampleInfo& info) { on_feedback(std::move(f), info); },
                         matched(kFeedback)),
      status_listener_([this](action_msgs::msg::dds_::GoalStatusArray_&& s,
                              const fdds::SampleInfo& info) { on_status(s, info); },
                       matched(kStatus)),
      result_listener_(
          [this](wire_action::PlanGrasps_ResultMessage_&& r) { enqueue(std::move(r)); },
          own_writers(own_result_writers_)),
      cancel_reply_listener_([this](wire::CancelReply_&& r) { on_cancel_reply(std::move(r)); },
                             matched(kCancelReply)),
      goal_writer_listener_([this](int count) {
        matched(kGoalWriter)(count);
        enqueue(MatchInput{});
      }),
      cancel_writer_listener_(matched(kCancelWriter)),
      directory_([this](const dds::ServerDirectory::Change& change) { enqueue(change); }) {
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
  participant_->reader(participant_->topic<PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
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
  participant_->get()->set_listener(&watch_, fdds::StatusMask::none());
}

Client::Impl::~Impl() {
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

bool Client::Impl::wait_for_server(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  // Every server has one status writer: wait (a little) until each of those has advertised
  // itself, so that the first goal already chooses among all of them.
  const auto start = Clock::now();
  if (!changed_.wait_for(lock, timeout, [this] { return all_matched_locked(); })) return false;
  const auto left =
      timeout - std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  changed_.wait_for(lock, std::min<Clock::duration>(left, std::chrono::seconds(1)), [this] {
    const int servers = static_cast<int>(directory_.servers().size());
    return servers >= matched_[kStatus] && own_event_writers_ >= servers &&
           own_result_writers_ >= servers;
  });
  return true;
}

std::function<void(int)> Client::Impl::own_writers(int& count) {
  return [this, &count](int writers) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count = writers;
    }
    changed_.notify_all();
  };
}

bool Client::Impl::server_available() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return all_matched_locked();
}

std::string Client::Impl::discovery_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::to_string(participants_found_) +
         " participants found; matched: " + std::to_string(matched_[kStatus]) + " status and " +
         std::to_string(matched_[kFeedback]) + " feedback writers, " +
         std::to_string(matched_[kCancelReply]) + " cancel-reply writers, " +
         std::to_string(matched_[kGoalWriter]) + " goal and " +
         std::to_string(matched_[kCancelWriter]) + " cancel readers; " +
         std::to_string(directory_.servers().size()) + " server states";
}

bool Client::Impl::all_matched_locked() const {
  for (int count : matched_)
    if (count <= 0) return false;
  return true;
}

std::function<void(int)> Client::Impl::matched(Endpoint endpoint) {
  return [this, endpoint](int count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_[endpoint] = count;
      if (all_matched_locked()) ever_matched_ = true;
      if (!(ever_matched_ && matched_[kStatus] == 0)) {
        lost_since_ns_ = 0;
      } else if (lost_since_ns_ == 0) {
        lost_since_ns_ = Clock::now().time_since_epoch().count();
      }
    }
    changed_.notify_all();
    notify_all_goals();
  };
}

void WriterMatchListener::on_publication_matched(fdds::DataWriter*,
                                                 const fdds::PublicationMatchedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status.current_count_change > 0) {
      std::array<std::uint8_t, 12> prefix{};
      for (std::size_t i = 0; i < prefix.size(); ++i)
        prefix[i] = status.last_subscription_handle.value[i];
      readers_[status.last_subscription_handle] = dds::participant_id(prefix);
    } else if (status.current_count_change < 0) {
      readers_.erase(status.last_subscription_handle);
    }
  }
  on_matched_(status.current_count);
}

std::set<Uuid> WriterMatchListener::participants() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<Uuid> ids;
  for (const auto& [handle, id] : readers_) ids.insert(id);
  return ids;
}

void Client::Impl::check_server() const {
  const std::int64_t since = lost_since_ns_;
  if (since != 0 && Clock::now().time_since_epoch().count() - since > server_grace_ns_) {
    throw ServerLost(
        "lost the graspga server (action " + action_name_ + ", domain " + std::to_string(domain_) +
        "): it stopped or is unreachable, and no server " + "came back within " +
        std::to_string(static_cast<long long>(server_grace_ns_ / 1'000'000'000)) + " s");
  }
}

// --- goals ----------------------------------------------------------------------------------

std::shared_ptr<Client::Impl::State> Client::Impl::track(const Uuid& id,
                                                         std::optional<Uuid> submitter) {
  std::lock_guard<std::mutex> lock(mutex_);
  forget_ended_locked();
  auto& state = states_[id];
  if (!state) state = std::make_shared<State>();
  state->submitter = submitter;
  // Anything that arrived before anyone asked (a late joiner's transient-local history).
  if (auto event = orphan_events_.find(id); event != orphan_events_.end()) {
    if (!submitter) apply_attached_event(*state, event->second);
    orphan_events_.erase(event);
  }
  if (auto result = orphan_results_.find(id); result != orphan_results_.end()) {
    // A result here before this client submitted the goal is another goal's (a reused id).
    if (!submitter) {
      std::lock_guard<std::mutex> goal_lock(state->mutex);
      state->result = std::move(result->second);
      state->acceptance = Acceptance::kAccepted;
    }
    orphan_results_.erase(result);
  }
  return state;
}

void Client::Impl::submit(const std::shared_ptr<State>& state, SendGoalRequest&& request,
                          bool name_server, double result_timeout_s) {
  const Uuid id = request.goal_id().uuid();
  const Uuid named = request.goal().server_id().uuid();
  const bool named_here = name_server && dds::is_zero(named);
  {
    std::lock_guard<std::mutex> goal_lock(state->mutex);
    state->request = std::make_shared<SendGoalRequest>(std::move(request));
    state->server = named;
    state->result_timeout_s = result_timeout_s;
  }
  const double now = steady_now();
  const double deadline =
      result_timeout_s > 0.0 ? now + result_timeout_s : std::numeric_limits<double>::infinity();
  std::vector<dds::DeliveryAction> actions;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A goal that names a server already is this client's to move, like one it names itself.
    actions =
        delivery_.submit(id, named_here || !dds::is_zero(named), deadline, now, wall_now(), named);
  }
  carry_out(actions);
}

void Client::Impl::publish_goal(const SendGoalRequest& request) {
  // DataWriter::write takes void* but only serializes the sample.
  if (!goal_writer_->write(const_cast<SendGoalRequest*>(&request))) {
    throw std::runtime_error("cannot publish the goal on " + topics_.goal);
  }
}

void Client::Impl::carry_out(const std::vector<dds::DeliveryAction>& actions) {
  for (const dds::DeliveryAction& action : actions) {
    switch (action.kind) {
      case dds::DeliveryAction::kSend:
        send_goal(action);
        break;
      case dds::DeliveryAction::kCancel: {
        // Its result timeout passed: ask its server to stop it, without waiting.
        wire::CancelRequest_ request;
        request.request_id().uuid(dds::make_uuid());
        request.goal_id().uuid(action.goal);
        request.server_id().uuid(action.server);
        cancel_writer_->write(&request);
        break;
      }
      case dds::DeliveryAction::kEnd:
        end_goal(action);
        break;
      case dds::DeliveryAction::kFailover:
        if (auto state = find(action.goal)) {
          std::lock_guard<std::mutex> lock(state->mutex);
          Failover failover;
          failover.from = action.from;
          failover.to = action.server;
          failover.lost_after_s = action.lost_after_s;
          state->failovers.push_back(failover);
          state->server = action.server;
          state->changed.notify_all();
        }
        break;
    }
  }
}

void Client::Impl::send_goal(const dds::DeliveryAction& action) {
  auto state = find(action.goal);
  if (!state) return;
  std::shared_ptr<const SendGoalRequest> request;
  {
    std::lock_guard<std::mutex> lock(state->mutex);
    if (!state->request || state->result) return;
    if (state->request->goal().server_id().uuid() != action.server ||
        state->request->goal().epoch() != action.epoch) {
      // Named, moved, or confirmed at a new epoch. Another thread may be writing the sample
      // (it holds it too): then the change goes to a copy.
      if (state->request.use_count() > 1)
        state->request = std::make_shared<SendGoalRequest>(*state->request);
      state->request->goal().server_id().uuid(action.server);
      state->request->goal().epoch(action.epoch);
    }
    request = state->request;
    if (!dds::is_zero(action.server)) state->server = action.server;
    state->epoch = action.epoch;
  }
  publish_goal(*request);
}

void Client::Impl::end_goal(const dds::DeliveryAction& action) {
  auto state = find(action.goal);
  if (!state) return;
  std::lock_guard<std::mutex> lock(state->mutex);
  auto ended_with = [&](std::int8_t status, const std::string& message) {
    ResultMessage result;
    result.goal_id().uuid(action.goal);
    result.server_id().uuid(action.server);
    result.status(status);
    result.result().message(message);
    state->result = std::move(result);
    state->status = status;
    state->request.reset();
  };
  switch (action.end) {
    case dds::DeliveryEnd::kResult:
      break;
    case dds::DeliveryEnd::kRejected:
      if (state->acceptance == Acceptance::kPending) {
        state->acceptance = Acceptance::kRejected;
        state->request.reset();
      } else {
        // The server this client moved the goal to would not take it.
        ended_with(dds::kStatusAborted, "its server was lost, and server " +
                                            dds::to_string(action.server) +
                                            " rejected it on failover: " + state->reason);
      }
      break;
    case dds::DeliveryEnd::kTimedOut: {
      std::ostringstream seconds;
      seconds << state->result_timeout_s;
      state->timed_out = true;
      state->timeout_message =
          "no result for goal " + dds::to_string(action.goal) + " within " + seconds.str() +
          " s (its result timeout)" +
          (dds::is_zero(action.server)
               ? std::string(": no server took it")
               : "; server " + dds::to_string(action.server) + " was asked to cancel it");
      state->request.reset();
      break;
    }
    case dds::DeliveryEnd::kCanceledLost:
      ended_with(dds::kStatusCanceled, dds::is_zero(action.server)
                                           ? "canceled before any server had it"
                                           : "canceled: its server " +
                                                 dds::to_string(action.server) +
                                                 " was lost before it confirmed the cancel");
      break;
  }
  state->changed.notify_all();
}

void Client::Impl::note_cancel(const std::shared_ptr<State>&, const Uuid& goal) {
  std::vector<dds::DeliveryAction> actions;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    actions = delivery_.note_cancel(goal);
  }
  carry_out(actions);
}

void Client::Impl::forget_ended_locked() {
  for (auto it = states_.begin(); it != states_.end();) {
    const auto& state = it->second;
    bool ended = false;
    if (state.use_count() == 1) {  // only this map holds it; handles and queued callbacks don't
      std::lock_guard<std::mutex> goal_lock(state->mutex);
      ended = state->result.has_value() || state->acceptance == Acceptance::kRejected ||
              state->timed_out;
    }
    if (ended) {
      delivery_.forget(it->first);
      it = states_.erase(it);
    } else {
      ++it;
    }
  }
}

std::size_t Client::Impl::tracked_goals() {
  std::lock_guard<std::mutex> lock(mutex_);
  forget_ended_locked();
  return states_.size();
}

std::set<Uuid> Client::Impl::servers_holding_goals() {
  std::set<Uuid> servers;
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, state] : states_) {
    std::lock_guard<std::mutex> goal_lock(state->mutex);
    if (state->submitter && !state->result && !dds::is_zero(state->server))
      servers.insert(state->server);
  }
  return servers;
}

std::shared_ptr<Client::Impl::State> Client::Impl::find(const Uuid& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = states_.find(id);
  return found == states_.end() ? nullptr : found->second;
}

void Client::Impl::notify_all_goals() {
  std::vector<std::shared_ptr<State>> states;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, state] : states_) states.push_back(state);
  }
  for (auto& state : states) {
    { std::lock_guard<std::mutex> lock(state->mutex); }
    state->changed.notify_all();
  }
}

void Client::Impl::follow_all_goals() {
  std::lock_guard<std::mutex> lock(attach_mutex_);
  if (attach_participant_) return;
  // Readers made on the client's own participant, once it had a reader of its own partition on
  // the same topic, missed results (Fast DDS 2.9): a second participant reads the others.
  attach_participant_ =
      std::make_unique<dds::Participant>(domain_, "graspga_client_attach", participant_options_);
  const std::vector<std::string> readable = dds::readable_client_partitions(
      attach_participant_->secured(), dds::participant_id(participant_->guid_prefix()));
  attach_participant_->reader(
      attach_participant_->topic<wire::GoalEvent_PubSubType>(topics_.goal_event),
      dds::reader_qos(dds::TopicKind::kEvent), &attached_event_listener_, readable);
  attach_participant_->reader(
      attach_participant_->topic<wire_action::PlanGrasps_ResultMessage_PubSubType>(topics_.result),
      dds::reader_qos(dds::TopicKind::kResult), &attached_result_listener_, readable);
}

// --- what arrives ---------------------------------------------------------------------------

void Client::Impl::enqueue(Input&& input) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    inbox_.push_back(std::move(input));
  }
  changed_.notify_all();
}

void Client::Impl::queue_callback(const std::shared_ptr<State>& state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    callback_queue_.push_back(state);
  }
  changed_.notify_all();
}

void Client::Impl::dispatch() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto next_tick = Clock::now();
  while (true) {
    changed_.wait_until(lock, next_tick,
                        [this] { return closing_ || !callback_queue_.empty() || !inbox_.empty(); });
    if (closing_) return;
    std::deque<Input> arrived;
    arrived.swap(inbox_);
    std::deque<std::shared_ptr<State>> callbacks;
    callbacks.swap(callback_queue_);
    lock.unlock();
    for (Input& input : arrived) handle(input);
    if (Clock::now() >= next_tick) {
      std::vector<dds::DeliveryAction> actions;
      {
        std::lock_guard<std::mutex> guard(mutex_);
        actions = delivery_.on_tick(steady_now(), wall_now());
      }
      carry_out(actions);
      next_tick = Clock::now() + std::chrono::milliseconds(100);
    }
    if (!arrived.empty()) notify_all_goals();
    for (auto& state : callbacks) {
      std::deque<Feedback> batch;
      std::function<void(const Feedback&)> callback;
      {
        std::lock_guard<std::mutex> goal_lock(state->mutex);
        batch.swap(state->feedback);
        callback = state->callback;
      }
      if (callback)
        for (const Feedback& f : batch) callback(f);
    }
    lock.lock();
  }
}

void Client::Impl::handle(Input& input) {
  std::vector<dds::DeliveryAction> actions;
  if (auto* change = std::get_if<dds::ServerDirectory::Change>(&input)) {
    std::lock_guard<std::mutex> lock(mutex_);
    actions =
        change->alive
            ? delivery_.on_server_state(dds::to_view(change->state), steady_now(), wall_now())
            : delivery_.on_server_lost(change->state.server_id().uuid(), steady_now(), wall_now());
  } else if (auto* lost = std::get_if<ServerLossInput>(&input)) {
    // A server whose state never reached this client is told lost by its participant.
    std::lock_guard<std::mutex> lock(mutex_);
    actions = delivery_.on_server_lost(lost->id, steady_now(), wall_now());
  } else if (std::get_if<MatchInput>(&input)) {
    const std::set<Uuid> servers = goal_writer_listener_.participants();
    std::lock_guard<std::mutex> lock(mutex_);
    actions = delivery_.on_matched(servers, steady_now(), wall_now());
  } else if (auto* event = std::get_if<wire::GoalEvent_>(&input)) {
    on_event(std::move(*event));
  } else if (auto* result = std::get_if<wire_action::PlanGrasps_ResultMessage_>(&input)) {
    on_result(std::move(*result));
  }
  carry_out(actions);
}

void Client::Impl::apply_attached_event(State& state, const wire::GoalEvent_& event) {
  std::lock_guard<std::mutex> lock(state.mutex);
  if (state.acceptance != Acceptance::kPending || state.result) return;
  if (event.accepted()) state.server = event.server_id().uuid();
  state.acceptance = event.accepted() ? Acceptance::kAccepted : Acceptance::kRejected;
  state.reason = event.reason();
}

void Client::Impl::on_event(wire::GoalEvent_&& event) {
  const Uuid id = event.goal_id().uuid();
  auto state = find(id);
  if (!state) {
    std::lock_guard<std::mutex> lock(mutex_);
    orphan_events_[id] = std::move(event);
    return;
  }
  if (!state->submitter) {
    apply_attached_event(*state, event);
    state->changed.notify_all();
    return;
  }
  // Another client's goal with the same id (its acceptance, or the rejection of a reused id).
  if (*state->submitter != event.client_id().uuid()) return;
  const Uuid server = event.server_id().uuid();
  std::vector<dds::DeliveryAction> actions;
  bool taken = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    actions = delivery_.on_event(id, server, event.epoch(), event.accepted(), steady_now());
    taken = event.accepted() && delivery_.server_of(id) == server &&
            delivery_.epoch_of(id) == std::max<std::uint32_t>(1, event.epoch());
  }
  {
    std::lock_guard<std::mutex> lock(state->mutex);
    if (!event.accepted()) state->reason = event.reason();
    if (taken) {
      state->server = server;
      state->epoch = std::max<std::uint32_t>(1, event.epoch());
      if (state->acceptance == Acceptance::kPending) state->acceptance = Acceptance::kAccepted;
    }
  }
  state->changed.notify_all();
  carry_out(actions);
}

void Client::Impl::on_result(wire_action::PlanGrasps_ResultMessage_&& result) {
  const Uuid id = result.goal_id().uuid();
  auto state = find(id);
  if (!state) {
    std::lock_guard<std::mutex> lock(mutex_);
    orphan_results_[id] = std::move(result);
    return;
  }
  bool take = true;
  if (state->submitter) {
    // Another client's goal with the same id.
    if (!dds::is_zero(result.client_id().uuid()) && result.client_id().uuid() != *state->submitter)
      return;
    std::lock_guard<std::mutex> lock(mutex_);
    take = delivery_.on_result(id, result.server_id().uuid(), result.epoch());
  }
  {
    std::lock_guard<std::mutex> lock(state->mutex);
    if (!take || state->result) return;
    state->status = result.status();
    state->server = result.server_id().uuid();
    state->result = std::move(result);
    state->request.reset();  // kept for resends and moves only
    if (state->acceptance == Acceptance::kPending) {
      state->acceptance = Acceptance::kAccepted;  // the result proves it
    }
  }
  state->changed.notify_all();
}

void Client::Impl::on_feedback(wire_action::PlanGrasps_FeedbackMessage_&& message,
                               const fdds::SampleInfo& info) {
  auto state = find(message.goal_id().uuid());
  if (!state) return;  // another client's goal
  bool has_callback = false;
  {
    std::lock_guard<std::mutex> lock(state->mutex);
    // Only the server that holds the goal now: one that lost it (stopped past the lease, say)
    // may still be finishing a generation.
    if (!dds::is_zero(state->server) && writer_participant(info) != state->server) return;
    state->feedback.push_back(std::move(message.feedback()));
    has_callback = static_cast<bool>(state->callback);
  }
  state->changed.notify_all();
  if (has_callback) queue_callback(state);
}

void Client::Impl::on_status(const action_msgs::msg::dds_::GoalStatusArray_& array,
                             const fdds::SampleInfo& info) {
  const Uuid server = writer_participant(info);
  for (const auto& status : array.status_list()) {
    auto state = find(status.goal_info().goal_id().uuid());
    if (!state) continue;
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      if (!dds::is_zero(state->server) && server != state->server) continue;
      if (state->result) continue;
      state->status = status.status();
    }
    state->changed.notify_all();
  }
}

void Client::Impl::on_cancel_reply(wire::CancelReply_&& reply) {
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

CancelOutcome Client::Impl::cancel(const Uuid& goal_id, const Uuid& client_id, const Uuid& server,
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

}  // namespace graspga::client
