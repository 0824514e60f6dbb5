// Delivery: handing goals and cancels to the fleet's delivery rules and carrying out what they
// decide (send, send again, move to another server on failover, end).
#include <cmath>
#include <limits>
#include <sstream>

#include "client_impl.h"

namespace graspga::client {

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
