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

std::vector<std::string> readable_client_partitions(bool secured, const Uuid& participant) {
  if (!secured) return {"", kEveryClientPartition};
  return {client_partition(participant).substr(0, std::string("graspga.client.").size() + 12) +
          "*"};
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

ServerView to_view(const wire::ServerState_& state) {
  ServerView view;
  view.id = state.server_id().uuid();
  view.accepting = state.accepting();
  view.workers = state.workers();
  view.max_queued = state.max_queued();
  view.unnamed_since = seconds_of(state.unnamed_since());
  view.incarnation = state.incarnation();
  auto claims = [](const std::vector<wire::GoalClaim_>& wire_claims) {
    std::vector<GoalClaim> claims;
    claims.reserve(wire_claims.size());
    for (const auto& claim : wire_claims) claims.push_back({claim.goal_id().uuid(), claim.epoch()});
    return claims;
  };
  view.running = claims(state.running());
  view.queued = claims(state.queued());
  view.recent = claims(state.recent());
  return view;
}

std::vector<wire::GoalClaim_> to_wire_claims(const std::vector<GoalClaim>& claims) {
  std::vector<wire::GoalClaim_> out(claims.size());
  for (std::size_t i = 0; i < claims.size(); ++i) {
    out[i].goal_id().uuid(claims[i].goal);
    out[i].epoch(claims[i].epoch);
  }
  return out;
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
