#include "protocol/fleet_machine.h"

#include <algorithm>
#include <sstream>

namespace graspga::dds {

namespace {

std::string seconds_text(double seconds) {
  std::ostringstream text;
  text.precision(3);
  text << seconds;
  return text.str();
}

}  // namespace

FleetMachine::FleetMachine(const Uuid& self, FleetTiming timing, double now, double wall,
                           FleetRuleSwitches switches)
    : self_(self),
      timing_(timing),
      switches_(switches),
      unnamed_since_(wall + timing.unnamed_settle_s),
      last_tick_(now) {}

GoalDecision FleetMachine::on_goal(const GoalArrival& arrival, double now, double wall) {
  GoalDecision decision;
  std::uint32_t epoch = std::max<std::uint32_t>(1, arrival.epoch);
  const bool unnamed = is_zero(arrival.named);
  if (!unnamed && arrival.named != self_) {
    elsewhere_[arrival.goal] = now;
    return decision;  // kIgnore: the named server answers
  }
  if (auto found = held_.find(arrival.goal); found != held_.end()) {
    Held& held = found->second;
    if (held.client != arrival.client || held.fingerprint != arrival.fingerprint) {
      decision.kind = GoalDecision::kRejectReused;
      decision.reason = "goal id " + to_string(arrival.goal) + " is already used by another goal" +
                        (held.client != arrival.client
                             ? " of client " + to_string(held.client)
                             : std::string(" of this client (a goal id is for one goal)"));
      return decision;
    }
    decision.kind = GoalDecision::kAnswerAgain;
    if (epoch > held.epoch) {
      // The goal's client moved it here again (a failover back, or a confirmation after this
      // server stalled): the work so far stands, at the new epoch.
      held.epoch = epoch;
      held.suspect = false;
      if (held.result_held) {
        held.result_held = false;
        held.ended = true;
        decision.release = true;
      }
      if (!unnamed) held.unnamed = false;
      note_recent(arrival.goal, epoch, now, timing_.memory_s);
      decision.adopted = true;
    }
    decision.epoch = held.epoch;
    return decision;
  }
  if (auto fenced = fenced_.find(arrival.goal); fenced != fenced_.end()) {
    // A goal given up here for another server: an older sample of it is stale; a newer epoch
    // is its client moving it here; sent again naming no server, it is this server's to decide
    // once no live server lists it (the one it was given up for is gone).
    const bool moved_here = !unnamed && epoch > fenced->second.first;
    bool listed_elsewhere = false;
    for (const auto& [id, peer] : peers_) {
      listed_elsewhere |=
          active_epoch(peer.view, arrival.goal) != 0 || recent_epoch(peer.view, arrival.goal) != 0;
    }
    if (!moved_here && !(unnamed && !listed_elsewhere)) return decision;  // kIgnore
    if (unnamed) epoch = std::max(epoch, fenced->second.first + 1);       // above every copy seen
    fenced_.erase(fenced);
  }
  if (unnamed) {
    if (shadows_.count(arrival.goal)) {
      decision.kind = GoalDecision::kShadow;
      return decision;
    }
    if (wall < unnamed_since_) {
      deferred_waiting_ = true;
      decision.kind = GoalDecision::kDefer;
      return decision;
    }
    for (const auto& [id, peer] : peers_) {
      if (recent_epoch(peer.view, arrival.goal) >= epoch &&
          active_epoch(peer.view, arrival.goal) == 0) {
        elsewhere_[arrival.goal] = now;  // it reached this server late: a peer ended it already
        return decision;                 // kIgnore
      }
    }
    const auto order = unnamed_goal_order(fleet(), arrival.goal, arrival.written);
    if (!order.empty() && order.front() != self_) {
      Shadow shadow;
      shadow.client = arrival.client;
      shadow.fingerprint = arrival.fingerprint;
      shadow.written = arrival.written;
      shadow.epoch = epoch;
      shadow.owner = order.front();
      // Each server later in the order waits one more claim time: the next one takes the goal
      // if its owner never lists it (the goal's writer may have reached only some servers).
      const auto rank = std::find(order.begin(), order.end(), self_) - order.begin();
      shadow.owner_deadline = now + timing_.claim_s * static_cast<double>(std::max<long>(rank, 1));
      for (const auto& [id, peer] : peers_) {
        if (const std::uint32_t listed = active_epoch(peer.view, arrival.goal);
            listed >= shadow.epoch) {
          shadow.owner = id;  // a peer's state listed it before the goal reached this server
          shadow.epoch = listed;
          shadow.listed = true;
        }
      }
      shadows_[arrival.goal] = shadow;
      decision.kind = GoalDecision::kShadow;
      return decision;
    }
  }
  Held held;
  held.client = arrival.client;
  held.fingerprint = arrival.fingerprint;
  held.epoch = epoch;
  held.unnamed = unnamed;
  held_[arrival.goal] = held;
  if (epoch >= 2) note_recent(arrival.goal, epoch, now, timing_.memory_s);
  decision.kind = GoalDecision::kAccept;
  decision.epoch = epoch;
  return decision;
}

std::vector<FleetAction> FleetMachine::on_peer_state(const ServerView& peer, double now) {
  std::vector<FleetAction> actions;
  if (peer.id == self_) return actions;
  peers_[peer.id] = Peer{peer, now};
  pending_losses_.erase(peer.id);
  auto consider = [&](const GoalClaim& claim, bool active) {
    if (auto found = held_.find(claim.goal); found != held_.end() && !found->second.ended) {
      const Held& held = found->second;
      const bool higher = claim.epoch > held.epoch;
      // Two servers take a goal naming no server at one epoch only if they disagreed on its
      // owner (a discovery race): the one with the lower rendezvous score gives way, and both
      // give way to one that has ended it already.
      const bool tie_lost =
          claim.epoch == held.epoch && held.unnamed &&
          (!active || rendezvous_score(claim.goal, peer.id) > rendezvous_score(claim.goal, self_));
      if (switches_.fencing && (higher || tie_lost)) {
        withdraw(claim.goal, claim.epoch,
                 "server " + to_string(peer.id) + " holds it at epoch " +
                     std::to_string(claim.epoch) + " (here " + std::to_string(held.epoch) + ")",
                 now, actions);
      }
    }
    if (auto shadow = shadows_.find(claim.goal); shadow != shadows_.end()) {
      if (!active) {
        elsewhere_[claim.goal] = now;
        actions.emplace_back(FleetAction::kForgetShadow, claim.goal);
        shadows_.erase(shadow);
      } else if (claim.epoch >= shadow->second.epoch) {
        shadow->second.owner = peer.id;
        shadow->second.epoch = claim.epoch;
        shadow->second.listed = true;
      }
    }
  };
  std::set<Uuid> listed;
  for (const auto* claims : {&peer.running, &peer.queued}) {
    for (const GoalClaim& claim : *claims) {
      listed.insert(claim.goal);
      consider(claim, true);
    }
  }
  for (const GoalClaim& claim : peer.recent)
    if (!listed.count(claim.goal)) consider(claim, false);
  // A shadow its owner listed and lists no more: the owner finished it.
  for (auto it = shadows_.begin(); it != shadows_.end();) {
    const bool finished =
        it->second.owner == peer.id && it->second.listed && !listed.count(it->first);
    if (finished) {
      elsewhere_[it->first] = now;
      actions.emplace_back(FleetAction::kForgetShadow, it->first);
      it = shadows_.erase(it);
    } else {
      ++it;
    }
  }
  return actions;
}

std::vector<FleetAction> FleetMachine::on_peer_lost(const Uuid& peer, double now) {
  std::vector<FleetAction> actions;
  if (now - last_tick_ > timing_.stall_s) {
    // The loss is told before the control loop has run again after a stall of its own.
    stall(now, now - last_tick_, actions);
    last_tick_ = now;
  }
  if (peer == self_ || !peers_.count(peer)) {
    // Not a server this one heard from: nothing of the fleet depends on it.
    return actions;
  }
  if (now < resumed_at_ + timing_.lease_s + timing_.state_period_s) {
    // Right after this server's own stall, its peers look lost because it heard nothing while
    // stopped: believe the loss only if the peer stays silent.
    pending_losses_[peer] = now + timing_.lease_s + timing_.state_period_s;
    return actions;
  }
  apply_loss(peer, now, actions);
  return actions;
}

void FleetMachine::apply_loss(const Uuid& peer, double now, std::vector<FleetAction>& actions) {
  peers_.erase(peer);
  pending_losses_.erase(peer);
  for (auto it = shadows_.begin(); it != shadows_.end();) {
    bool taken_here = false;
    if (it->second.owner == peer) {
      it->second.passed_over.insert(peer);
      advance_shadow(it->first, it->second, now, actions, taken_here);
    }
    it = taken_here ? shadows_.erase(it) : std::next(it);
  }
}

void FleetMachine::advance_shadow(const Uuid& goal, Shadow& shadow, double now,
                                  std::vector<FleetAction>& actions, bool& taken_here) {
  std::vector<ServerView> candidates;
  for (const ServerView& server : fleet())
    if (!shadow.passed_over.count(server.id)) candidates.push_back(server);
  const auto order = unnamed_goal_order(candidates, goal, shadow.written);
  if (order.empty()) {
    shadow.owner = Uuid{};
    shadow.owner_deadline = now + timing_.claim_s;
    return;
  }
  if (order.front() == self_) {
    take_over(goal, shadow, now, actions);
    taken_here = true;
    return;
  }
  shadow.owner = order.front();
  shadow.listed = false;
  const auto rank = std::find(order.begin(), order.end(), self_) - order.begin();
  shadow.owner_deadline = now + timing_.claim_s * static_cast<double>(std::max<long>(rank, 1));
}

void FleetMachine::take_over(const Uuid& goal, const Shadow& shadow, double now,
                             std::vector<FleetAction>& actions) {
  Held held;
  held.client = shadow.client;
  held.fingerprint = shadow.fingerprint;
  held.epoch = shadow.epoch + 1;
  held.unnamed = true;
  held_[goal] = held;
  note_recent(goal, held.epoch, now, timing_.memory_s);
  FleetAction action(FleetAction::kTakeOver, goal, held.epoch);
  action.reason = is_zero(shadow.owner) ? "no server took it"
                                        : "server " + to_string(shadow.owner) +
                                              (shadow.listed ? " was lost" : " did not take it");
  actions.push_back(action);
}

void FleetMachine::note_recent(const Uuid& goal, std::uint32_t epoch, double now, double keep_s) {
  Recent& recent = recent_[goal];
  recent.epoch = std::max(recent.epoch, epoch);
  recent.since = now;
  recent.until = std::max(recent.until, now + keep_s);
}

std::vector<FleetAction> FleetMachine::on_tick(double now, double wall) {
  std::vector<FleetAction> actions;
  const double gap = now - last_tick_;
  if (gap > timing_.stall_s) stall(now, gap, actions);
  last_tick_ = now;
  if (deferred_waiting_ && wall >= unnamed_since_) {
    deferred_waiting_ = false;
    actions.emplace_back(FleetAction::kRetryDeferred);
  }
  for (auto it = pending_losses_.begin(); it != pending_losses_.end();) {
    if (now >= it->second) {
      const Uuid peer = it->first;
      it = pending_losses_.erase(it);
      apply_loss(peer, now, actions);
    } else {
      ++it;
    }
  }
  if (switches_.claim_timeout) {
    for (auto it = shadows_.begin(); it != shadows_.end();) {
      bool taken_here = false;
      Shadow& shadow = it->second;
      if (!shadow.listed && now >= shadow.owner_deadline) {
        if (!is_zero(shadow.owner)) shadow.passed_over.insert(shadow.owner);
        advance_shadow(it->first, shadow, now, actions, taken_here);
      }
      it = taken_here ? shadows_.erase(it) : std::next(it);
    }
  }
  std::vector<std::pair<Uuid, std::uint32_t>> unconfirmed;
  for (auto& [goal, held] : held_) {
    if (!held.suspect || now < held.suspect_until) continue;
    if (!held.unnamed) {
      // Its client decides where a goal that names a server runs; it did not confirm this
      // server, so it has moved the goal (or is gone).
      unconfirmed.emplace_back(goal, held.epoch);
      continue;
    }
    held.suspect = false;
    if (held.result_held) {
      held.result_held = false;
      held.ended = true;
      note_recent(goal, held.epoch, now, timing_.ended_memory_s);
      actions.emplace_back(FleetAction::kRelease, goal, held.epoch);
    }
  }
  for (const auto& [goal, epoch] : unconfirmed) {
    withdraw(goal, epoch,
             "its client did not confirm it within " + seconds_text(timing_.confirm_s) +
                 " s of this server's stall",
             now, actions);
  }
  // Forget what is old enough that no sample of it can still arrive.
  auto older = [&](double when) { return now - when > timing_.memory_s; };
  for (auto it = fenced_.begin(); it != fenced_.end();)
    it = older(it->second.second) ? fenced_.erase(it) : std::next(it);
  for (auto it = elsewhere_.begin(); it != elsewhere_.end();)
    it = older(it->second) ? elsewhere_.erase(it) : std::next(it);
  for (auto it = recent_.begin(); it != recent_.end();)
    it = now > it->second.until ? recent_.erase(it) : std::next(it);
  for (auto it = shadows_.begin(); it != shadows_.end();) {
    // Kept at most as long as a result: a goal whose every holder rejected it.
    if (now - it->second.owner_deadline > timing_.memory_s) {
      actions.emplace_back(FleetAction::kForgetShadow, it->first);
      it = shadows_.erase(it);
    } else {
      ++it;
    }
  }
  return actions;
}

void FleetMachine::stall(double now, double seconds, std::vector<FleetAction>& actions) {
  ++incarnation_;
  resumed_at_ = now;
  if (switches_.hold_after_stall) {
    for (auto& [goal, held] : held_) {
      if (held.ended) continue;
      held.suspect = true;
      held.suspect_until = now + timing_.confirm_s;
    }
  }
  // Time jumped for the shadows' deadlines too: give their owners their full time again.
  for (auto& [goal, shadow] : shadows_)
    shadow.owner_deadline = std::max(shadow.owner_deadline, now + timing_.claim_s);
  FleetAction action(FleetAction::kStalled);
  action.seconds = seconds;
  actions.push_back(action);
}

ResultDecision FleetMachine::on_finished(const Uuid& goal, double now) {
  ResultDecision decision;
  const auto found = held_.find(goal);
  if (found == held_.end()) return decision;  // withdrawn meanwhile: no result
  if (now - last_tick_ > timing_.stall_s) {
    // The work ended before the control loop noticed the stall: the same rules apply.
    std::vector<FleetAction> ignored;
    stall(now, now - last_tick_, ignored);
    last_tick_ = now;
  }
  Held& held = found->second;
  if (held.suspect) {
    held.result_held = true;
    return decision;
  }
  held.ended = true;
  if (held.unnamed) note_recent(goal, held.epoch, now, timing_.ended_memory_s);
  decision.publish = true;
  decision.epoch = held.epoch;
  return decision;
}

void FleetMachine::withdraw(const Uuid& goal, std::uint32_t fenced_at, const std::string& why,
                            double now, std::vector<FleetAction>& actions) {
  actions.emplace_back(FleetAction::kWithdraw, goal, fenced_at, why);
  held_.erase(goal);
  recent_.erase(goal);  // it did not go here after all
  fenced_[goal] = {fenced_at, now};
}

void FleetMachine::forget(const Uuid& goal) { held_.erase(goal); }

void FleetMachine::give_up(const Uuid& goal, double now) {
  const auto found = held_.find(goal);
  if (found == held_.end()) return;
  fenced_[goal] = {found->second.epoch, now};
  held_.erase(found);
  recent_.erase(goal);
}

void FleetMachine::expire(const Uuid& goal) { held_.erase(goal); }

ServerView FleetMachine::own_view() const {
  ServerView view;
  view.id = self_;
  view.accepting = accepting_;
  view.unnamed_since = unnamed_since_;
  view.incarnation = incarnation_;
  view.running = claims();
  view.recent = recent();
  return view;
}

std::vector<ServerView> FleetMachine::fleet() const {
  std::vector<ServerView> fleet;
  for (const auto& [id, peer] : peers_) fleet.push_back(peer.view);
  fleet.push_back(own_view());
  return fleet;
}

std::vector<GoalClaim> FleetMachine::claims() const {
  std::vector<GoalClaim> claims;
  for (const auto& [goal, held] : held_)
    if (!held.ended) claims.push_back({goal, held.epoch});
  return claims;
}

std::vector<GoalClaim> FleetMachine::recent() const {
  std::vector<std::pair<double, GoalClaim>> by_time;
  for (const auto& [goal, entry] : recent_) by_time.push_back({entry.since, {goal, entry.epoch}});
  std::sort(by_time.begin(), by_time.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second.goal < b.second.goal;
  });
  std::vector<GoalClaim> recent;
  const std::size_t skip =
      by_time.size() > timing_.max_recent ? by_time.size() - timing_.max_recent : 0;
  for (std::size_t i = skip; i < by_time.size(); ++i) recent.push_back(by_time[i].second);
  return recent;
}

std::uint32_t FleetMachine::epoch_of(const Uuid& goal) const {
  const auto found = held_.find(goal);
  return found == held_.end() ? 0 : found->second.epoch;
}

bool FleetMachine::held_elsewhere(const Uuid& goal) const {
  if (elsewhere_.count(goal) || fenced_.count(goal)) return true;
  for (const auto& [id, peer] : peers_)
    if (active_epoch(peer.view, goal) != 0 || recent_epoch(peer.view, goal) != 0) return true;
  return false;
}

bool FleetMachine::default_replier() const {
  for (const auto& [id, peer] : peers_)
    if (id < self_) return false;
  return true;
}

bool FleetMachine::suspect(const Uuid& goal) const {
  const auto found = held_.find(goal);
  return found != held_.end() && found->second.suspect;
}

}  // namespace graspga::dds
