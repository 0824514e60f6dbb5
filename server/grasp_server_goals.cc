#include "server/goal_runner.h"
#include "server/grasp_server_impl.h"

namespace graspga::dds {

void GraspServer::Impl::publish_event_locked(const BookGoal& goal, bool accepted,
                                             const std::string& reason) {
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

Uuid GraspServer::Impl::client_of(const IncomingGoal& incoming) const {
  const Uuid named = incoming.request.goal().client_id().uuid();
  if (participant_->secured() && is_zero(named)) return incoming.sender;
  return named;
}

void GraspServer::Impl::refuse_locked(const IncomingGoal& incoming, std::uint32_t epoch,
                                      std::uint64_t fingerprint, const std::string& reason) {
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

void GraspServer::Impl::handle_goal_locked(IncomingGoal& incoming) {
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

void GraspServer::Impl::answer_again_locked(IncomingGoal& incoming, const GoalDecision& decision) {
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

void GraspServer::Impl::accept_locked(IncomingGoal& incoming, std::uint32_t epoch,
                                      std::uint64_t fingerprint) {
  auto& message = incoming.request;
  const Uuid id = message.goal_id().uuid();
  auto refuse = [&](const std::string& reason) {
    fleet_.forget(id);
    refuse_locked(incoming, epoch, fingerprint, reason);
  };
  if (!fleet_.accepting()) return refuse("the server is shutting down");
  if (book_.queue_length() >= options_.max_queued) {
    return refuse("the queue is full: " + std::to_string(book_.queue_length()) +
                  " goals are waiting (--max-queued " + std::to_string(options_.max_queued) + ")");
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
    goal_hand(goal->request.parameters);  // a wrong hand is refused now, not run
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

bool GraspServer::Impl::may_cancel_locked(const BookGoal& goal, const Uuid& sender) const {
  return !participant_->secured() || goal.sender == sender;
}

bool GraspServer::Impl::known_elsewhere_locked(const Uuid& goal_id) const {
  return fleet_.held_elsewhere(goal_id) || fleet_.shadows(goal_id);
}

void GraspServer::Impl::handle_cancel_locked(const wire::CancelRequest_& request,
                                             const Uuid& sender) {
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
          unknown_cancels_.push_back({Clock::now() + unknown_cancel_wait(), request, {}, goal_id});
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

Clock::duration GraspServer::Impl::unknown_cancel_wait() const {
  return seconds(fleet_.timing().state_period_s + 0.5);
}

void GraspServer::Impl::answer_unknown_cancels_locked() {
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

void GraspServer::Impl::cancel_goal_locked(const GoalPtr& goal, const std::string& why) {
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

void GraspServer::Impl::finish_locked(const GoalPtr& goal,
                                      wire_action::PlanGrasps_ResultMessage_&& result) {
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

void GraspServer::Impl::publish_result_locked(const GoalPtr& goal, std::uint32_t epoch) {
  goal->result_held = false;
  goal->epoch = epoch;
  goal->result->epoch(epoch);
  goal->status = goal->result->status();
  // Logged before the result goes out: a client that holds a result can always find the line
  // of the server that sent it, even when that server is killed the next instant.
  log("goal " + to_string(goal->id) + " " + status_name(goal->status) + ": " +
      goal->result->result().message());
  endpoints_->publish_result(*goal->result);
  if (viz_) viz_->result(goal->id, goal->result->result());
  publish_status_locked();
  publish_state_locked();
  if (auto waiting = result_waiters_.find(goal->id); waiting != result_waiters_.end()) {
    for (const auto& to : waiting->second) reply_result_locked(*goal, to);
    result_waiters_.erase(waiting);
  }
}

void GraspServer::Impl::publish_status_locked() {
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

void GraspServer::Impl::expire_results_locked() {
  const auto due = book_.expired(
      Clock::now(), std::chrono::duration<double>(options_.result_expiry_s), options_.max_results);
  for (const auto& [id, by_age] : due) {
    const GoalPtr goal = book_.find(id);
    endpoints_->expire(id, goal->client_id);
    log("goal " + to_string(id) + " result expired" +
        (by_age ? std::string()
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

void GraspServer::Impl::shutdown_locked(std::unique_lock<std::mutex>& lock) {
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

}  // namespace graspga::dds
