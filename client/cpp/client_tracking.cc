// Goal tracking: what arrives for a goal (acceptance, feedback, status, result, cancel replies)
// and the goals this client follows.
#include <cmath>
#include <limits>
#include <sstream>

#include "client_impl.h"

namespace graspga::client {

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

}  // namespace graspga::client
