#include "server/grasp_server_impl.h"

namespace graspga::dds {

void GraspServer::Impl::write_state_locked() {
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

void GraspServer::Impl::publish_state_locked() {
  if (state_dirty_) return;
  state_dirty_ = true;
  wake_control_loop();  // order: mutex_, then inbox_mutex_
}

void GraspServer::Impl::handle_peer_locked(const ServerDirectory::Change& change) {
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

void GraspServer::Impl::handle_fleet_locked(const std::vector<FleetAction>& actions) {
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

void GraspServer::Impl::withdraw_locked(const GoalPtr& goal, const std::string& why) {
  book_.unqueue(goal);
  goal->withdrawn = true;
  goal->cancel_requested = true;
  book_.erase(goal->id);
  log("goal " + to_string(goal->id) + " withdrawn: " + why);
  publish_status_locked();
  publish_state_locked();
}

void GraspServer::Impl::handle_participant_found_locked(const Uuid& participant,
                                                        const std::string& name) {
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

void GraspServer::Impl::handle_participant_lost_locked(const Uuid& participant, bool left) {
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

void GraspServer::Impl::retire_gone_clients_locked() {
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

void GraspServer::Impl::cancel_orphans_locked() {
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

}  // namespace graspga::dds
