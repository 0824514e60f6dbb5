#include "protocol/delivery_machine.h"

#include <algorithm>

namespace graspga::dds {

DeliveryMachine::DeliveryMachine(DeliveryTiming timing, DeliveryRuleSwitches switches)
    : timing_(timing), switches_(switches) {}

std::vector<DeliveryAction> DeliveryMachine::submit(const Uuid& id, bool named, double deadline,
                                                    double now, double wall, const Uuid& server) {
  std::vector<DeliveryAction> actions;
  Goal goal;
  goal.named = named;
  goal.target = server;
  goal.pinned = !is_zero(server);
  goal.submitted = now;
  goal.deadline = deadline;
  Goal& kept = goals_[id] = goal;
  try_send(id, kept, now, wall, actions);
  return actions;
}

bool DeliveryMachine::reachable(const Uuid& server) const {
  const auto found = servers_.find(server);
  return found != servers_.end() && found->second.has_state && matched_.count(server) != 0;
}

std::vector<ServerView> DeliveryMachine::reachable_views() const {
  std::vector<ServerView> views;
  for (const auto& [id, server] : servers_)
    if (server.has_state && matched_.count(id)) views.push_back(server.view);
  return views;
}

std::vector<ServerView> DeliveryMachine::servers() const {
  std::vector<ServerView> views;
  for (const auto& [id, server] : servers_)
    if (server.has_state) views.push_back(server.view);
  return views;
}

std::map<Uuid, int> DeliveryMachine::pending_by_server() const {
  // A goal this client sent that its server's last state does not list yet (not answered, or
  // answered with the state still on its way) is counted on top of that state.
  std::map<Uuid, int> pending;
  for (const auto& [id, goal] : goals_) {
    if (goal.ended || !goal.named || is_zero(goal.target)) continue;
    const auto server = servers_.find(goal.target);
    if (server == servers_.end() || active_epoch(server->second.view, id) < goal.epoch)
      ++pending[goal.target];
  }
  return pending;
}

void DeliveryMachine::try_send(const Uuid& id, Goal& goal, double now, double wall,
                               std::vector<DeliveryAction>& actions) {
  if (goal.ended || goal.sent) return;
  if (goal.named) {
    if (!is_zero(goal.target) && (servers_.count(goal.target) || goal.pinned)) {
      // Confirming the goal to the server that holds it: wait for that server's reader.
      if (reachable(goal.target)) send(id, goal, goal.target, now, wall, actions);
      return;
    }
    const auto server = pick_server(reachable_views(), pending_by_server(), id);
    if (server) send(id, goal, *server, now, wall, actions);
    return;
  }
  // A goal naming no server goes to every server at once: write it only once the writer has
  // matched the reader of every server this client knows.
  bool any = false;
  for (const auto& [server_id, server] : servers_) {
    if (!server.has_state) continue;
    if (!matched_.count(server_id)) return;
    any = true;
  }
  if (any) send(id, goal, Uuid{}, now, wall, actions);
}

void DeliveryMachine::send(const Uuid& id, Goal& goal, const Uuid& server, double now, double wall,
                           std::vector<DeliveryAction>& actions) {
  if (goal.moving_from && goal.named) {
    // A goal naming no server moves when a server takes it (on_event, on_server_state).
    if (*goal.moving_from != server) {
      DeliveryAction failover(DeliveryAction::kFailover, id, server, goal.epoch);
      failover.from = *goal.moving_from;
      failover.lost_after_s = goal.lost_after_s;
      actions.push_back(failover);
    }
    goal.moving_from.reset();
  }
  if (goal.named) goal.target = server;
  goal.sent = true;
  goal.accepted = false;
  goal.sent_wall = wall;
  goal.resend_interval = timing_.resend_s;
  goal.next_resend = now + timing_.resend_s;
  goal.unlisted_since = -1.0;
  actions.emplace_back(DeliveryAction::kSend, id, server, goal.epoch);
}

void DeliveryMachine::taken_by(const Uuid& id, Goal& goal, const Uuid& server, std::uint32_t epoch,
                               double now, std::vector<DeliveryAction>& actions) {
  // The servers moved it: off a lost holder, or at a higher epoch (a takeover). At one epoch two
  // servers only raced to take it.
  const Uuid from = goal.moving_from ? *goal.moving_from : goal.holder;
  const bool moved = goal.moving_from
                         ? server != *goal.moving_from
                         : epoch > goal.epoch && !is_zero(goal.holder) && goal.holder != server;
  if (moved) {
    DeliveryAction failover(DeliveryAction::kFailover, id, server, epoch);
    failover.from = from;
    failover.lost_after_s = goal.moving_from ? goal.lost_after_s : now - goal.submitted;
    actions.push_back(failover);
  }
  goal.moving_from.reset();
  goal.epoch = epoch;
  goal.holder = server;
  goal.accepted = true;
}

void DeliveryMachine::move(Goal& goal, const Uuid& from, double now) {
  ++goal.epoch;
  goal.target = Uuid{};
  goal.pinned = false;
  goal.holder = Uuid{};
  goal.sent = false;
  goal.accepted = false;
  if (!goal.moving_from) {
    goal.moving_from = from;
    goal.lost_after_s = now - goal.submitted;
  }
}

void DeliveryMachine::end(const Uuid& id, Goal& goal, DeliveryEnd how,
                          std::vector<DeliveryAction>& actions) {
  goal.ended = true;
  DeliveryAction action(DeliveryAction::kEnd, id, goal.named ? goal.target : goal.holder,
                        goal.epoch);
  action.end = how;
  actions.push_back(action);
}

std::vector<DeliveryAction> DeliveryMachine::on_server_state(const ServerView& view, double now,
                                                             double wall) {
  std::vector<DeliveryAction> actions;
  Server& server = servers_[view.id];
  const bool known = server.has_state;
  const std::uint32_t previous_incarnation = server.view.incarnation;
  server.view = view;
  server.has_state = true;
  pending_losses_.erase(view.id);
  const bool stalled = known && view.incarnation != previous_incarnation;
  for (auto& [id, goal] : goals_) {
    if (goal.ended) continue;
    if (goal.named) {
      if (goal.target != view.id) continue;
      if (stalled && goal.sent && switches_.confirm_on_stall) {
        // The server stalled long enough that its peers may have given it up, and it holds
        // this goal's result until the goal's client says where the goal runs: here, at a new
        // epoch, keeping the work done so far.
        ++goal.epoch;
        goal.sent = false;
        goal.accepted = false;
        continue;
      }
      if (!goal.accepted) continue;
      const bool listed =
          active_epoch(view, id) >= goal.epoch || recent_epoch(view, id) >= goal.epoch;
      if (listed) {
        goal.unlisted_since = -1.0;
      } else if (goal.unlisted_since < 0.0) {
        goal.unlisted_since = now;
      }
    } else {
      const std::uint32_t epoch = active_epoch(view, id);
      if (epoch == 0 || epoch < goal.epoch) {
        // Its holder stopped listing it, without having ended it: it gave the goal up.
        if (goal.accepted && view.id == goal.holder) {
          if (recent_epoch(view, id) >= goal.epoch) {
            goal.unlisted_since = -1.0;
          } else if (goal.unlisted_since < 0.0) {
            goal.unlisted_since = now;
          }
        }
        continue;
      }
      goal.unlisted_since = -1.0;
      taken_by(id, goal, view.id, epoch, now, actions);
    }
  }
  for (auto& [id, goal] : goals_) try_send(id, goal, now, wall, actions);
  return actions;
}

std::vector<DeliveryAction> DeliveryMachine::on_matched(const std::set<Uuid>& matched, double now,
                                                        double wall) {
  std::vector<DeliveryAction> actions;
  matched_ = matched;
  // A server whose loss waits to be believed (this client stalled) and whose reader matched
  // again was only out of sight.
  for (const Uuid& id : matched) pending_losses_.erase(id);
  for (auto& [id, goal] : goals_) try_send(id, goal, now, wall, actions);
  return actions;
}

std::vector<DeliveryAction> DeliveryMachine::on_server_lost(const Uuid& server, double now,
                                                            double wall) {
  std::vector<DeliveryAction> actions;
  if (last_tick_ >= 0.0 && now - last_tick_ > timing_.stall_s) {
    resumed_at_ = now;  // told before this client's next tick after a stall of its own
    last_tick_ = now;
  }
  if (now < resumed_at_ + timing_.lease_s + timing_.state_period_s) {
    // This client stalled: the server may only look lost; believe it if it stays silent.
    pending_losses_[server] = now + timing_.lease_s + timing_.state_period_s;
    return actions;
  }
  apply_loss(server, now, wall, actions);
  return actions;
}

void DeliveryMachine::apply_loss(const Uuid& lost, double now, double wall,
                                 std::vector<DeliveryAction>& actions) {
  servers_.erase(lost);
  pending_losses_.erase(lost);
  for (auto& [id, goal] : goals_) {
    if (goal.ended) continue;
    if (goal.named) {
      if (goal.target != lost) continue;
      if (goal.cancel_requested) {
        end(id, goal, DeliveryEnd::kCanceledLost, actions);
        continue;
      }
      move(goal, lost, now);
      try_send(id, goal, now, wall, actions);
      continue;
    }
    if (!is_zero(goal.holder) && goal.holder != lost) continue;
    // The servers move a goal that names none, unless no server left was taking such goals
    // when it was sent (all joined later: a restarted server, say): then this client names one.
    bool heard = false;
    for (const auto& [server_id, server] : servers_) {
      heard |=
          server.has_state && server.view.accepting && server.view.unnamed_since <= goal.sent_wall;
    }
    if (!goal.sent) continue;
    if (heard) {
      // The survivor that holds it for the lost server takes it over; sent again, it also
      // reaches a survivor that never received it (the sample was lost on the way).
      if (!is_zero(goal.holder) && !goal.moving_from) {
        goal.moving_from = goal.holder;
        goal.lost_after_s = now - goal.submitted;
      }
      goal.holder = Uuid{};
      goal.accepted = false;
      goal.sent = false;
      try_send(id, goal, now, wall, actions);
      continue;
    }
    goal.named = true;
    move(goal, lost, now);
    try_send(id, goal, now, wall, actions);
  }
}

std::vector<DeliveryAction> DeliveryMachine::on_event(const Uuid& id, const Uuid& server,
                                                      std::uint32_t epoch, bool accepted,
                                                      double now) {
  std::vector<DeliveryAction> actions;
  const auto found = goals_.find(id);
  if (found == goals_.end() || found->second.ended) return actions;
  Goal& goal = found->second;
  if (goal.named) {
    if (server != goal.target || std::max<std::uint32_t>(epoch, 1) != goal.epoch) return actions;
    if (!accepted) {
      end(id, goal, DeliveryEnd::kRejected, actions);
      return actions;
    }
    goal.accepted = true;
    goal.holder = server;
    goal.unlisted_since = -1.0;
    return actions;
  }
  epoch = std::max<std::uint32_t>(epoch, 1);
  if (epoch < goal.epoch) return actions;
  if (!accepted) {
    end(id, goal, DeliveryEnd::kRejected, actions);
    return actions;
  }
  taken_by(id, goal, server, epoch, now, actions);
  return actions;
}

bool DeliveryMachine::on_result(const Uuid& id, const Uuid& server, std::uint32_t epoch) {
  const auto found = goals_.find(id);
  if (found == goals_.end() || found->second.ended) return false;
  Goal& goal = found->second;
  epoch = std::max<std::uint32_t>(epoch, 1);
  // The current epoch's result, or an earlier epoch's from the very server that holds the
  // current one (the same run: the server moved it to the new epoch). Another server's result
  // of an older epoch is fenced: that server lost the goal.
  const Uuid& current = goal.named ? goal.target : goal.holder;
  if (switches_.fence_results && epoch < goal.epoch && server != current) return false;
  goal.ended = true;
  return true;
}

std::vector<DeliveryAction> DeliveryMachine::on_tick(double now, double wall) {
  std::vector<DeliveryAction> actions;
  if (last_tick_ >= 0.0 && now - last_tick_ > timing_.stall_s) resumed_at_ = now;
  last_tick_ = now;
  for (auto it = pending_losses_.begin(); it != pending_losses_.end();) {
    if (now < it->second) {
      ++it;
      continue;
    }
    const Uuid server = it->first;
    it = pending_losses_.erase(it);
    apply_loss(server, now, wall, actions);
  }
  for (auto& [id, goal] : goals_) {
    if (goal.ended) continue;
    if (now >= goal.deadline) {
      const Uuid server = goal.named ? goal.target : goal.holder;
      end(id, goal, DeliveryEnd::kTimedOut, actions);
      if (goal.sent && !is_zero(server)) actions.emplace_back(DeliveryAction::kCancel, id, server);
      continue;
    }
    if (!goal.sent) {
      try_send(id, goal, now, wall, actions);
      continue;
    }
    if (!goal.accepted) {
      if (!switches_.resend || now < goal.next_resend) continue;
      if (goal.named && !reachable(goal.target)) continue;  // its loss moves it
      goal.resend_interval = std::min(goal.resend_interval * 2.0, timing_.resend_max_s);
      goal.next_resend = now + goal.resend_interval;
      actions.emplace_back(DeliveryAction::kSend, id, goal.named ? goal.target : Uuid{},
                           goal.epoch);
      continue;
    }
    if (goal.unlisted_since >= 0.0 && now - goal.unlisted_since >= timing_.unlisted_s) {
      // Its server stopped listing it and no result came: it gave the goal up (or never had
      // it). Send it again: a goal naming a server at a new epoch, so that no stale copy
      // anywhere counts; one naming none as it was, for the servers to decide again.
      if (goal.named) ++goal.epoch;
      if (!goal.named) goal.holder = Uuid{};
      goal.sent = false;
      goal.accepted = false;
      goal.unlisted_since = -1.0;
      try_send(id, goal, now, wall, actions);
    }
  }
  return actions;
}

std::vector<DeliveryAction> DeliveryMachine::note_cancel(const Uuid& id) {
  std::vector<DeliveryAction> actions;
  const auto found = goals_.find(id);
  if (found == goals_.end() || found->second.ended) return actions;
  Goal& goal = found->second;
  goal.cancel_requested = true;
  if (!goal.sent && !goal.moving_from) end(id, goal, DeliveryEnd::kCanceledLost, actions);
  return actions;
}

void DeliveryMachine::forget(const Uuid& id) { goals_.erase(id); }

Uuid DeliveryMachine::server_of(const Uuid& id) const {
  const auto found = goals_.find(id);
  if (found == goals_.end()) return Uuid{};
  const Goal& goal = found->second;
  return goal.named && !is_zero(goal.target) ? goal.target : goal.holder;
}

std::uint32_t DeliveryMachine::epoch_of(const Uuid& id) const {
  const auto found = goals_.find(id);
  return found == goals_.end() ? 0 : found->second.epoch;
}

bool DeliveryMachine::ended(const Uuid& id) const {
  const auto found = goals_.find(id);
  return found != goals_.end() && found->second.ended;
}

}  // namespace graspga::dds
