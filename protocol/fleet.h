#pragma once
/// @file
/// How several graspga servers share one action on the wire (docs/dds-contract.md, "Many
/// servers"): participant ids, the per-client partitions, stamps, the ServerState_ every server
/// advertises as the fleet's rules read it (fleet_rules.h), and the directory of live servers
/// each participant keeps from those advertisements.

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
#include "protocol/fleet_rules.h"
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

/// The partitions of goal events and results a participant may read: unsecured, the default
/// one and every client's; with DDS-Security, those of its own identity only,
/// "graspga.client.<the first 12 hex digits of its id>*" (the first 6 bytes of a secured
/// participant's GUID prefix hash its certificate's subject, so every participant of one
/// identity shares them; docs/security.md, "Tenants").
std::vector<std::string> readable_client_partitions(bool secured, const Uuid& participant);

/// Seconds since the epoch as a stamp, and back. Stamps compare by (sec, nanosec).
Stamp stamp_from_seconds(double seconds);
double seconds_of(const Stamp& stamp);
bool stamp_before_or_at(const Stamp& a, const Stamp& b);

/// What the fleet's rules (fleet_rules.h) read of a server's advertised state.
ServerView to_view(const wire::ServerState_& state);

/// The claims as the wire carries them.
std::vector<wire::GoalClaim_> to_wire_claims(const std::vector<GoalClaim>& claims);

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
