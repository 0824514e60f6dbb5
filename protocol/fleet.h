#pragma once
/// @file
/// How several graspga servers share one action (docs/dds-contract.md, "Many servers"): the
/// ServerState_ every server advertises, the directory of live servers each participant keeps
/// from those advertisements, which server a client names for a goal (the most free capacity),
/// and which one server takes a goal that names none (highest rendezvous score among the
/// servers taking such goals when it was written). Pure rules plus one listener; no I/O.

#include <chrono>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "graspga.h"
#include "protocol/uuid.h"

namespace graspga::dds {

namespace wire = ::graspga_interfaces::msg::dds_;
using Stamp = builtin_interfaces::msg::dds_::Time_;

/// A participant's id as graspga uses it on the wire: its 12-byte GUID prefix, zero-padded.
Uuid participant_id(const std::array<std::uint8_t, 12>& guid_prefix);
/// The GUID prefix inside a participant id (its first 12 bytes).
std::array<std::uint8_t, 12> guid_prefix_of(const Uuid& participant_id);

/// The DDS partition of one client's goal events and results, "graspga.client.<32 hex digits
/// of its id>": servers write a client's there, so a client receives only its own (its start-up
/// cost does not grow with other clients' stored results). Goals with a zero client id use the
/// default partition.
std::string client_partition(const Uuid& client_id);
/// The pattern of every client's partition, for observers and attached goals.
inline constexpr const char* kEveryClientPartition = "graspga.client.*";

/// Seconds since the epoch as a stamp, and back. Stamps compare by (sec, nanosec).
Stamp stamp_from_seconds(double seconds);
double seconds_of(const Stamp& stamp);
bool stamp_before_or_at(const Stamp& a, const Stamp& b);

/// The goals a server's state lists, running or queued.
std::set<Uuid> listed_goals(const wire::ServerState_& server);

/// Goals a server can take now without waiting: workers + max_queued - running - queued.
int free_capacity(const wire::ServerState_& server);

/// The server a client should name for its next goal: the accepting server with the most free
/// worker slots (workers - running - queued - `pending`: goals this client sent it that its
/// state does not list yet), then the most free capacity, then the highest rendezvous score of
/// `goal_id` (so concurrent clients spread instead of herding). Nothing if none accepts.
std::optional<Uuid> pick_server(const std::vector<wire::ServerState_>& servers,
                                const std::map<Uuid, int>& pending, const Uuid& goal_id);

/// A deterministic 64-bit score of (goal, server): every participant computes the same.
std::uint64_t rendezvous_score(const Uuid& goal_id, const Uuid& server_id);

/// The server that takes a goal naming no server, written at `written`: among the accepting
/// servers whose unnamed_since is at or before `written`, the highest rendezvous score; if none
/// qualifies, among all accepting servers. Nothing if no server accepts.
std::optional<Uuid> unnamed_goal_owner(const std::vector<wire::ServerState_>& servers,
                                       const Uuid& goal_id, const Stamp& written);

/// The live servers of an action, kept from the ServerState_ topic: a DataReaderListener that
/// records each server's latest state and forgets a server whose instance is disposed (it left)
/// or loses its writer (its participant's lease ran out). `on_change` runs on a Fast DDS thread
/// after each change, outside the directory's lock: it must only queue.
class ServerDirectory final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  /// A server's new state, or its departure (`alive` false, `state` its last known state).
  struct Change {
    bool alive = true;
    wire::ServerState_ state;
  };
  using Callback = std::function<void(const Change&)>;

  explicit ServerDirectory(Callback on_change = {}) : on_change_(std::move(on_change)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  /// A server's writer unmatched (its participant left or was lost): the server is gone, even
  /// if no NOT_ALIVE sample reaches the reader.
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;

  /// Every live server's latest state, ordered by id.
  std::vector<wire::ServerState_> servers() const;
  /// One live server's latest state.
  std::optional<wire::ServerState_> find(const Uuid& server_id) const;

 private:
  /// Forgets `id` and reports it gone, if it was known.
  void forget(const Uuid& id);

  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, Uuid> ids_;
  std::map<Uuid, wire::ServerState_> servers_;
  Callback on_change_;
};

}  // namespace graspga::dds
