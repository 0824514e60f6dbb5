#include "protocol/fleet_rules.h"

#include <algorithm>
#include <tuple>

namespace graspga::dds {

namespace {

std::uint32_t epoch_in(const std::vector<GoalClaim>& claims, const Uuid& goal) {
  for (const GoalClaim& claim : claims)
    if (claim.goal == goal) return claim.epoch;
  return 0;
}

}  // namespace

int free_capacity(const ServerView& server) {
  return server.workers + server.max_queued - static_cast<int>(server.running.size()) -
         static_cast<int>(server.queued.size());
}

std::uint32_t active_epoch(const ServerView& server, const Uuid& goal) {
  return std::max(epoch_in(server.running, goal), epoch_in(server.queued, goal));
}

std::uint32_t recent_epoch(const ServerView& server, const Uuid& goal) {
  return epoch_in(server.recent, goal);
}

std::uint64_t rendezvous_score(const Uuid& goal_id, const Uuid& server_id) {
  // FNV-1a over both ids, then a splitmix64 finalizer: cheap, stable across platforms.
  std::uint64_t h = 14695981039346656037ull;
  for (std::uint8_t byte : goal_id) h = (h ^ byte) * 1099511628211ull;
  for (std::uint8_t byte : server_id) h = (h ^ byte) * 1099511628211ull;
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

std::optional<Uuid> pick_server(const std::vector<ServerView>& servers,
                                const std::map<Uuid, int>& pending, const Uuid& goal_id) {
  std::optional<Uuid> best;
  std::tuple<int, int, std::uint64_t> best_key{};
  for (const ServerView& server : servers) {
    if (!server.accepting) continue;
    const auto found = pending.find(server.id);
    const int extra = found == pending.end() ? 0 : found->second;
    const int busy = static_cast<int>(server.running.size() + server.queued.size()) + extra;
    const auto key = std::make_tuple(server.workers - busy, free_capacity(server) - extra,
                                     rendezvous_score(goal_id, server.id));
    if (!best || key > best_key) {
      best = server.id;
      best_key = key;
    }
  }
  return best;
}

std::vector<Uuid> unnamed_goal_order(const std::vector<ServerView>& servers, const Uuid& goal_id,
                                     double written) {
  std::vector<std::pair<std::uint64_t, Uuid>> settled, all;
  for (const ServerView& server : servers) {
    if (!server.accepting) continue;
    const auto entry = std::make_pair(rendezvous_score(goal_id, server.id), server.id);
    all.push_back(entry);
    if (server.unnamed_since <= written) settled.push_back(entry);
  }
  auto& chosen = settled.empty() ? all : settled;
  std::sort(chosen.begin(), chosen.end(), [](const auto& a, const auto& b) { return a > b; });
  std::vector<Uuid> order;
  for (const auto& [score, id] : chosen) order.push_back(id);
  return order;
}

std::optional<Uuid> unnamed_goal_owner(const std::vector<ServerView>& servers, const Uuid& goal_id,
                                       double written) {
  const auto order = unnamed_goal_order(servers, goal_id, written);
  if (order.empty()) return std::nullopt;
  return order.front();
}

}  // namespace graspga::dds
