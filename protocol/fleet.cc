#include "protocol/fleet.h"

#include <algorithm>
#include <cmath>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <tuple>

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;

Uuid participant_id(const std::array<std::uint8_t, 12>& guid_prefix) {
  Uuid id{};
  std::copy(guid_prefix.begin(), guid_prefix.end(), id.begin());
  return id;
}

std::array<std::uint8_t, 12> guid_prefix_of(const Uuid& participant_id) {
  std::array<std::uint8_t, 12> prefix{};
  std::copy_n(participant_id.begin(), prefix.size(), prefix.begin());
  return prefix;
}

std::string client_partition(const Uuid& client_id) {
  static const char* digits = "0123456789abcdef";
  std::string name = "graspga.client.";
  for (std::uint8_t byte : client_id) {
    name += digits[byte >> 4];
    name += digits[byte & 15];
  }
  return name;
}

Stamp stamp_from_seconds(double seconds) {
  Stamp stamp;
  const double whole = std::floor(seconds);
  stamp.sec(static_cast<std::int32_t>(whole));
  stamp.nanosec(static_cast<std::uint32_t>(std::min(999999999.0, (seconds - whole) * 1e9)));
  return stamp;
}

double seconds_of(const Stamp& stamp) { return stamp.sec() + stamp.nanosec() * 1e-9; }

bool stamp_before_or_at(const Stamp& a, const Stamp& b) {
  return std::make_tuple(a.sec(), a.nanosec()) <= std::make_tuple(b.sec(), b.nanosec());
}

std::set<Uuid> listed_goals(const wire::ServerState_& server) {
  std::set<Uuid> goals;
  for (const auto& id : server.running()) goals.insert(id.uuid());
  for (const auto& id : server.queued()) goals.insert(id.uuid());
  return goals;
}

int free_capacity(const wire::ServerState_& server) {
  return server.workers() + server.max_queued() - static_cast<int>(server.running().size()) -
         static_cast<int>(server.queued().size());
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

std::optional<Uuid> pick_server(const std::vector<wire::ServerState_>& servers,
                                const std::map<Uuid, int>& pending, const Uuid& goal_id) {
  std::optional<Uuid> best;
  std::tuple<int, int, std::uint64_t> best_key{};
  for (const auto& server : servers) {
    if (!server.accepting()) continue;
    const Uuid& id = server.server_id().uuid();
    const auto found = pending.find(id);
    const int extra = found == pending.end() ? 0 : found->second;
    const int busy = static_cast<int>(server.running().size() + server.queued().size()) + extra;
    const auto key = std::make_tuple(server.workers() - busy, free_capacity(server) - extra,
                                     rendezvous_score(goal_id, id));
    if (!best || key > best_key) {
      best = id;
      best_key = key;
    }
  }
  return best;
}

std::optional<Uuid> unnamed_goal_owner(const std::vector<wire::ServerState_>& servers,
                                       const Uuid& goal_id, const Stamp& written) {
  auto highest = [&](bool settled_only) {
    std::optional<Uuid> best;
    std::uint64_t best_score = 0;
    for (const auto& server : servers) {
      if (!server.accepting()) continue;
      if (settled_only && !stamp_before_or_at(server.unnamed_since(), written)) continue;
      const std::uint64_t score = rendezvous_score(goal_id, server.server_id().uuid());
      if (!best || score > best_score) {
        best = server.server_id().uuid();
        best_score = score;
      }
    }
    return best;
  };
  if (auto owner = highest(true)) return owner;
  return highest(false);
}

void ServerDirectory::on_data_available(fdds::DataReader* reader) {
  wire::ServerState_ sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ids_[info.instance_handle] = sample.server_id().uuid();
        servers_[sample.server_id().uuid()] = sample;
      }
      if (on_change_) on_change_(Change{true, sample});
    } else if (info.instance_state != fdds::ALIVE_INSTANCE_STATE) {
      std::optional<Uuid> id;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (const auto found = ids_.find(info.instance_handle); found != ids_.end()) {
          id = found->second;
        }
      }
      if (id) forget(*id);
    }
  }
}

void ServerDirectory::on_subscription_matched(fdds::DataReader*,
                                              const fdds::SubscriptionMatchedStatus& status) {
  if (status.current_count_change >= 0) return;
  std::array<std::uint8_t, 12> prefix{};
  for (std::size_t i = 0; i < prefix.size(); ++i)
    prefix[i] = status.last_publication_handle.value[i];
  forget(participant_id(prefix));
}

void ServerDirectory::forget(const Uuid& id) {
  Change change;
  change.alive = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto server = servers_.find(id);
    if (server == servers_.end()) return;
    change.state = server->second;
    servers_.erase(server);
    for (auto it = ids_.begin(); it != ids_.end();) {
      it = it->second == id ? ids_.erase(it) : std::next(it);
    }
  }
  if (on_change_) on_change_(change);
}

std::vector<wire::ServerState_> ServerDirectory::servers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<wire::ServerState_> out;
  for (const auto& [id, state] : servers_) out.push_back(state);
  return out;
}

std::optional<wire::ServerState_> ServerDirectory::find(const Uuid& server_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = servers_.find(server_id);
  if (found == servers_.end()) return std::nullopt;
  return found->second;
}

}  // namespace graspga::dds
