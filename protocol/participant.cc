#include "protocol/participant.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

// The factory is process-wide: load each profile file once.
std::mutex profile_mutex;

fdds::DomainParticipantQos participant_qos(const std::string& name,
                                           const ParticipantOptions& options) {
  const std::string& profile_file = options.profile_file;
  const double lease_s = options.lease_s;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  std::lock_guard<std::mutex> lock(profile_mutex);
  fdds::DomainParticipantQos qos;
  factory->get_default_participant_qos(qos);  // FASTRTPS_DEFAULT_PROFILES_FILE, if set
  if (profile_file.empty() && std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") == nullptr) {
    // UDPv4 only, with 4 MB socket buffers (as profiles/udp_only.xml). Fast DDS 2.9's shared
    // memory transport, its default, lost the discovery of about 1 in 100 short-lived clients
    // when clients came and went by the hundred (tests/chaos/chaos.py load: 2 to 17 of 200, and
    // more once killed processes had left their /dev/shm files behind; 0 of 200 over UDP), and
    // over loopback UDP was no faster here (docs/performance.md). profiles/large_samples.xml
    // selects shared memory for very large objects on one host.
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = 4 * 1024 * 1024;
    udp->receiveBufferSize = 4 * 1024 * 1024;
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(udp);
  }
  if (!profile_file.empty()) {
    if (!std::filesystem::is_regular_file(profile_file)) {
      throw std::runtime_error("Fast DDS profile '" + profile_file + "' does not exist");
    }
    if (factory->load_XML_profiles_file(profile_file) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS profile '" + profile_file + "' could not be loaded");
    }
    // Loading a file does not change Fast DDS's default participant QoS: take the named one.
    if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS profile '" + profile_file +
                               "' has no participant profile named '" + kParticipantProfile + "'");
    }
  }
  if (!options.ros_enclave.empty()) {
    const std::string user_data = "enclave=" + options.ros_enclave + ";";
    qos.user_data().data_vec(
        std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
  }
  if (const int loss = test_packet_loss_percent(); loss > 0) {
    // Fast DDS's test transport: UDPv4 that drops `loss` % of the datagrams it sends (every
    // message kind alike, discovery included); no shared memory, which would bypass it.
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    lossy->percentageOfMessagesToDrop = static_cast<std::uint8_t>(loss);
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(lossy);
  }
  if (!options.security_dir.empty()) {
    const auto security = security_properties(options.security_dir);
    for (const auto& property : security.properties()) {
      qos.properties().properties().push_back(property);
    }
  }
  qos.name(name);
  const auto seconds = static_cast<std::int32_t>(lease_s);
  const auto nanos = static_cast<std::uint32_t>((lease_s - seconds) * 1e9);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(seconds, nanos);
  const double announce = std::max(0.1, lease_s / 3.0);
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(
      static_cast<std::int32_t>(announce),
      static_cast<std::uint32_t>((announce - std::floor(announce)) * 1e9));
  return qos;
}

}  // namespace

int test_packet_loss_percent() {
  const char* env = std::getenv(kTestPacketLossVariable);
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long value = std::strtol(env, &end, 10);
  if (*end != '\0' || value < 0 || value > 99) {
    throw std::runtime_error(std::string(kTestPacketLossVariable) + ": '" + env +
                             "' is not a whole percentage in [0, 99]");
  }
  return static_cast<int>(value);
}

Participant::Participant(int domain, const std::string& name, const ParticipantOptions& options,
                         fdds::DomainParticipantListener* listener)
    : security_dir_(options.security_dir) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain),
                                             participant_qos(name, options), listener,
                                             fdds::StatusMask::none());
  if (participant_ == nullptr && secured()) {
    throw SecurityError("Fast DDS refused the credentials in security directory '" + security_dir_ +
                        "' on domain " + std::to_string(domain) + ": check that " +
                        kSecurityCertificateFile + " is signed by " + kSecurityCaFile +
                        " and matches " + kSecurityKeyFile + ", that " + kSecurityGovernanceFile +
                        " and " + kSecurityPermissionsFile + " are signed by " + kSecurityCaFile +
                        ", and that " + kSecurityPermissionsFile + " grants " +
                        kSecurityCertificateFile + "'s subject this domain");
  }
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw std::runtime_error("cannot create a DDS publisher or subscriber");
  }
}

Participant::~Participant() {
  detach_listeners();
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::array<std::uint8_t, 12> Participant::guid_prefix() const {
  std::array<std::uint8_t, 12> prefix{};
  const auto& value = participant_->guid().guidPrefix.value;
  std::copy(std::begin(value), std::end(value), prefix.begin());
  return prefix;
}

void Participant::detach_listeners() {
  participant_->set_listener(nullptr);
  for (auto* reader : readers_) reader->set_listener(nullptr);
  for (auto* writer : writers_) writer->set_listener(nullptr);
}

fdds::Topic* Participant::make_topic(const std::string& name, fdds::TypeSupport type) {
  if (auto found = topics_.find(name); found != topics_.end()) return found->second;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK &&
      participant_->find_type(type.get_type_name()).empty()) {
    throw std::runtime_error("cannot register DDS type " + type.get_type_name());
  }
  fdds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("cannot create DDS topic " + name);
  topics_[name] = topic;
  return topic;
}

fdds::Publisher* Participant::publisher(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return publisher_;
  auto& found = partition_publishers_[partitions];
  if (found == nullptr) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    for (const auto& name : partitions) qos.partition().push_back(name.c_str());
    found = participant_->create_publisher(qos);
    if (found == nullptr) throw std::runtime_error("cannot create a DDS publisher");
  }
  return found;
}

fdds::Subscriber* Participant::subscriber(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return subscriber_;
  auto& found = partition_subscribers_[partitions];
  if (found == nullptr) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& name : partitions) qos.partition().push_back(name.c_str());
    found = participant_->create_subscriber(qos);
    if (found == nullptr) throw std::runtime_error("cannot create a DDS subscriber");
  }
  return found;
}

fdds::DataWriter* Participant::writer(fdds::Topic* topic, const fdds::DataWriterQos& qos,
                                      fdds::DataWriterListener* listener,
                                      const std::vector<std::string>& partitions) {
  fdds::DataWriter* writer = publisher(partitions)->create_datawriter(topic, qos, listener);
  if (writer == nullptr) endpoint_failed("publish", topic->get_name(), partitions);
  writers_.push_back(writer);
  return writer;
}

fdds::DataReader* Participant::reader(fdds::Topic* topic, const fdds::DataReaderQos& qos,
                                      fdds::DataReaderListener* listener,
                                      const std::vector<std::string>& partitions) {
  fdds::DataReader* reader = subscriber(partitions)->create_datareader(topic, qos, listener);
  if (reader == nullptr) endpoint_failed("subscribe", topic->get_name(), partitions);
  readers_.push_back(reader);
  return reader;
}

void ParticipantWatch::on_participant_discovery(
    fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  Uuid id{};
  std::copy_n(info.info.m_guid.guidPrefix.value, 12, id.begin());
  if (info.status == Status::DISCOVERED_PARTICIPANT) {
    if (on_found_) on_found_(id, info.info.m_participantName.to_string());
    return;
  }
  if (info.status != Status::REMOVED_PARTICIPANT && info.status != Status::DROPPED_PARTICIPANT)
    return;
  on_lost_(id, info.status == Status::REMOVED_PARTICIPANT);
}

void Participant::endpoint_failed(const std::string& action, const std::string& topic,
                                  const std::vector<std::string>& partitions) const {
  const std::string entity = action == "publish" ? "writer" : "reader";
  if (!secured()) throw std::runtime_error("cannot create a DDS " + entity + " on " + topic);
  std::string where = partitions.empty() ? " (default partition)" : " (partitions";
  for (const auto& partition : partitions) where += " '" + partition + "'";
  if (!partitions.empty()) where += ")";
  throw SecurityError("cannot create a DDS " + entity + " on " + topic + where +
                      ": the permissions in '" +
                      (std::filesystem::path(security_dir_) / kSecurityPermissionsFile).string() +
                      "' do not allow this identity to " + action + " it");
}

void Participant::delete_writer(fdds::DataWriter* writer) {
  const auto found = std::find(writers_.begin(), writers_.end(), writer);
  if (found == writers_.end()) return;
  writers_.erase(found);
  writer->set_listener(nullptr);
  const_cast<fdds::Publisher*>(writer->get_publisher())->delete_datawriter(writer);
}

}  // namespace graspga::dds
