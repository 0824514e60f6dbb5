#pragma once
/// @file
/// A DomainParticipant with one publisher and one subscriber, owning every entity it makes, so
/// the server and the clients create topics, writers and readers in one line each and tear them
/// all down deterministically.

#include <array>
#include <cstdint>
#include <exception>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "protocol/security.h"
#include "protocol/uuid.h"

namespace graspga::dds {

/// A generated PubSubType made safe to share between threads and peers. Every topic graspga
/// makes uses it.
/// - deserialize() refuses a malformed sample (returns false: Fast DDS then drops it) instead of
///   letting Fast CDR's exceptions out: the generated code catches only a buffer that ends
///   early, so a peer's sample with, say, a boolean byte of 2 would throw through
///   DataReader::take() and end the process.
/// - getKey() runs one call at a time: the generated one serializes the key into a buffer and an
///   MD5 state that are members of the type, and a topic's writer and reader share the type, so
///   a server writing its ServerState_ while receiving another server's raced on them
///   (ThreadSanitizer, FleetTest): a key hash could be computed from the other sample's bytes.
template <typename PubSubType>
class CheckedPubSubType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const std::exception&) {  // fastcdr::exception::Exception, std::bad_alloc, ...
      return false;
    }
  }

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override {
    std::lock_guard<std::mutex> lock(key_mutex_);
    return PubSubType::getKey(data, handle, force_md5);
  }

 private:
  std::mutex key_mutex_;
};

/// Name of the participant profile graspga takes from a --profile XML file.
inline constexpr const char* kParticipantProfile = "graspga";

/// The environment variable of a test facility (docs/dds-contract.md, "Transports"): set to a
/// percentage P, every participant of the process sends over Fast DDS's test UDPv4 transport,
/// which drops P % of the datagrams it sends, instead of its usual transports (a --profile
/// included), with no shared memory.
inline constexpr const char* kTestPacketLossVariable = "GRASPGA_TEST_PACKET_LOSS";

/// The percentage GRASPGA_TEST_PACKET_LOSS asks for; 0 when unset or empty.
/// @throws std::runtime_error if it is not a whole number in [0, 99].
int test_packet_loss_percent();

/// How a participant talks: transports, security and lease.
struct ParticipantOptions {
  /// A Fast DDS XML file whose participant profile named kParticipantProfile gives the
  /// transports; empty: Fast DDS's defaults (FASTRTPS_DEFAULT_PROFILES_FILE, else shared memory +
  /// UDPv4).
  std::string profile_file;
  /// A security directory (protocol/security.h, docs/security.md); empty: no DDS-Security.
  std::string security_dir;
  /// The DDS lease in seconds: a peer that dies is noticed within it.
  double lease_s = 3.0;
  /// A ROS 2 security enclave (e.g. "/") put in the participant's user data as rmw does
  /// ("enclave=/;"): ROS 2 takes only such participants into its graph. Empty: none.
  std::string ros_enclave;
};

/// Tells of remote participants found, and of those lost (their lease ran out) or gone, by
/// participant id (the GUID prefix, zero-padded, as fleet.h's participant_id). Runs on a Fast
/// DDS thread: the callbacks must only queue.
class ParticipantWatch final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using Found = std::function<void(const Uuid& id, const std::string& name)>;
  /// `left` is true when the participant said goodbye (it was deleted: its id never comes
  /// back), false when its lease ran out (it died, stopped, or only this side stalled).
  using Lost = std::function<void(const Uuid& id, bool left)>;
  explicit ParticipantWatch(Lost on_lost, Found on_found = {})
      : on_lost_(std::move(on_lost)), on_found_(std::move(on_found)) {}
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  Lost on_lost_;
  Found on_found_;
};

/// Owns a DomainParticipant and everything created through it.
class Participant {
 public:
  /// Creates the participant on `domain` as `options` say. `listener`, if given, hears of remote
  /// participants found and lost (no entity statuses).
  /// @throws SecurityError (protocol/security.h) if the security directory is bad or Fast DDS
  ///         refuses its credentials; std::runtime_error if the profile cannot be loaded or an
  ///         entity cannot be created.
  Participant(int domain, const std::string& name, const ParticipantOptions& options = {},
              eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic `name` of type `PubSubType` (its type registered once).
  template <typename PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    eprosima::fastdds::dds::TypeSupport type(new CheckedPubSubType<PubSubType>());
    return make_topic(name, type);
  }

  /// A writer in the DDS partitions `partitions` (none: the default partition); its readers
  /// are those whose partitions match (patterns such as "graspga.client.*" allowed).
  /// @throws SecurityError if the participant is secured and its permissions do not allow the
  ///         writer, std::runtime_error if it cannot be created otherwise.
  eprosima::fastdds::dds::DataWriter* writer(
      eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataWriterQos& qos,
      eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const std::vector<std::string>& partitions = {});
  /// A reader in the DDS partitions `partitions` (none: the default partition; "" names it in
  /// a list). @throws SecurityError if the participant is secured and its permissions do not
  /// allow the reader, std::runtime_error if it cannot be created otherwise.
  eprosima::fastdds::dds::DataReader* reader(eprosima::fastdds::dds::Topic* topic,
                                             const eprosima::fastdds::dds::DataReaderQos& qos,
                                             eprosima::fastdds::dds::DataReaderListener* listener,
                                             const std::vector<std::string>& partitions = {});

  /// Deletes a writer made by writer() (its instances are unregistered: readers see them
  /// NOT_ALIVE_NO_WRITERS and a late joiner is sent nothing of them).
  void delete_writer(eprosima::fastdds::dds::DataWriter* writer);

  /// Detaches every listener, so no callback runs during teardown.
  void detach_listeners();

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }

  /// True if the participant runs DDS-Security (it was given a security directory).
  bool secured() const { return !security_dir_.empty(); }

  /// The participant's GUID prefix: the first 12 bytes of every one of its endpoints' GUIDs.
  std::array<std::uint8_t, 12> guid_prefix() const;

 private:
  eprosima::fastdds::dds::Topic* make_topic(const std::string& name,
                                            eprosima::fastdds::dds::TypeSupport type);
  /// The error for an endpoint that could not be created ("publish" or "subscribe").
  [[noreturn]] void endpoint_failed(const std::string& action, const std::string& topic,
                                    const std::vector<std::string>& partitions) const;

  std::string security_dir_;

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* subscriber(const std::vector<std::string>& partitions);

  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Publisher*> partition_publishers_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Subscriber*> partition_subscribers_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::vector<eprosima::fastdds::dds::DataReader*> readers_;
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
};

}  // namespace graspga::dds
