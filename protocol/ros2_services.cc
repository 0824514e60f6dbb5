#include "protocol/ros2_services.h"

#include <fastdds/rtps/common/InstanceHandle.h>

#include <algorithm>
#include <stdexcept>

#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "rmw_dds_commonPubSubTypes.h"

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

RosActionServices ros_action_services(const std::string& action_name) {
  action_topics(action_name);  // validates the name
  const auto service = [&](const std::string& name) {
    const std::string base = action_name + "/_action/" + name;
    return RosServiceTopics{"rq/" + base + "Request", "rr/" + base + "Reply"};
  };
  return {service("send_goal"), service("cancel_goal"), service("get_result")};
}

namespace {

template <typename Qos>
Qos service_qos() {
  Qos qos;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = {5, 0};
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  // Goals and results are variable-sized (object point sets, grasps): grow buffers as needed.
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.data_sharing().off();  // no shared memory (action_topics.cc)
  return qos;
}

}  // namespace

fdds::DataWriterQos ros_service_writer_qos() {
  auto qos = service_qos<fdds::DataWriterQos>();
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  return qos;
}

fdds::DataReaderQos ros_service_reader_qos() { return service_qos<fdds::DataReaderQos>(); }

RosRequestId ros_request_id(const fdds::SampleInfo& info) {
  RosRequestId id{info.sample_identity.writer_guid(), info.sample_identity.sequence_number()};
  const rtps::GUID_t& reply_reader = info.related_sample_identity.writer_guid();
  if (reply_reader != rtps::GUID_t::unknown()) id.guid = reply_reader;
  return id;
}

bool is_reader_guid(const rtps::GUID_t& guid) { return (guid.entityId.value[3] & 0x04) != 0; }

rtps::WriteParams reply_parameters(const RosRequestId& request) {
  rtps::WriteParams params;
  params.related_sample_identity().writer_guid() = request.guid;
  params.related_sample_identity().sequence_number() = request.sequence;
  return params;
}

rtps::WriteParams request_parameters(const rtps::GUID_t& reply_reader) {
  rtps::WriteParams params;
  params.related_sample_identity().writer_guid() = reply_reader;
  return params;
}

bool RosReplyWriter::deliverable_locked(const RosRequestId& request) const {
  return !is_reader_guid(request.guid) || matched_readers_.count(request.guid) != 0;
}

void RosReplyWriter::write_locked(void* sample, const RosRequestId& request) {
  if (writer_ == nullptr) return;
  auto params = reply_parameters(request);
  writer_->write(sample, params);
}

int RosReplyWriter::flush(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  int dropped = 0;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (deliverable_locked(it->to)) {
      it->write(*this, it->to);
      it = pending_.erase(it);
    } else if (now >= it->deadline) {
      ++dropped;  // rmw_fastrtps: "client will not receive response"
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  return dropped;
}

std::size_t RosReplyWriter::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.size();
}

void RosReplyWriter::on_publication_matched(fdds::DataWriter*,
                                            const fdds::PublicationMatchedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const rtps::GUID_t reader = rtps::iHandle2GUID(status.last_subscription_handle);
    if (status.current_count_change > 0) {
      matched_readers_.insert(reader);
    } else if (status.current_count_change < 0) {
      matched_readers_.erase(reader);
    }
  }
  if (on_change_) on_change_();
}

RosGraphLayout parse_ros_graph_layout(const std::string& text) {
  if (text == "jazzy" || text == "iron" || text == "kilted" || text == "rolling") {
    return RosGraphLayout::kJazzy;
  }
  if (text == "humble") return RosGraphLayout::kHumble;
  throw std::invalid_argument("ROS 2 distribution '" + text +
                              "' is not one of humble, iron, jazzy, kilted, rolling");
}

namespace {

/// Humble's layout under the one type name both layouts share on the wire.
class HumbleParticipantEntitiesInfoPubSubType
    : public rmw_dds_common_humble::msg::dds_::ParticipantEntitiesInfo_PubSubType {
 public:
  HumbleParticipantEntitiesInfoPubSubType() {
    setName(rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType().getName());
  }
};

fdds::DataWriterQos discovery_info_qos() {
  fdds::DataWriterQos qos;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.data_sharing().off();
  return qos;
}

template <typename Gid>
Gid gid_of(const rtps::GUID_t& guid) {
  Gid gid;
  auto& data = gid.data();
  std::fill(data.begin(), data.end(), 0);
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), data.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), data.begin() + 12);
  return gid;
}

template <typename Info, typename Node, typename Gid>
Info entities_info(const rtps::GUID_t& participant, const std::string& node_namespace,
                   const std::string& node_name, const std::vector<rtps::GUID_t>& readers,
                   const std::vector<rtps::GUID_t>& writers) {
  Info info;
  info.gid(gid_of<Gid>(participant));
  Node node;
  node.node_namespace(node_namespace);
  node.node_name(node_name);
  for (const auto& reader : readers) node.reader_gid_seq().push_back(gid_of<Gid>(reader));
  for (const auto& writer : writers) node.writer_gid_seq().push_back(gid_of<Gid>(writer));
  info.node_entities_info_seq().push_back(std::move(node));
  return info;
}

}  // namespace

RosNodeAnnouncer::RosNodeAnnouncer(Participant& participant, RosGraphLayout layout,
                                   std::string node_namespace, std::string node_name)
    : participant_(participant),
      layout_(layout),
      namespace_(std::move(node_namespace)),
      name_(std::move(node_name)) {
  constexpr const char* kTopic = "ros_discovery_info";  // no rt/: avoid_ros_namespace_conventions
  auto* topic =
      layout_ == RosGraphLayout::kJazzy
          ? participant_.topic<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(
                kTopic)
          : participant_.topic<HumbleParticipantEntitiesInfoPubSubType>(kTopic);
  writer_ = participant_.writer(topic, discovery_info_qos());
}

RosNodeAnnouncer::~RosNodeAnnouncer() = default;

rtps::GUID_t RosNodeAnnouncer::writer_guid() const { return guid_of(writer_); }

void RosNodeAnnouncer::publish(const std::vector<rtps::GUID_t>& readers,
                               const std::vector<rtps::GUID_t>& writers) {
  rtps::GUID_t participant;
  participant.guidPrefix = writer_->guid().guidPrefix;
  participant.entityId = rtps::c_EntityId_RTPSParticipant;
  if (layout_ == RosGraphLayout::kJazzy) {
    using namespace rmw_dds_common::msg::dds_;
    auto info = entities_info<ParticipantEntitiesInfo_, NodeEntitiesInfo_, Gid_>(
        participant, namespace_, name_, readers, writers);
    writer_->write(&info);
  } else {
    using namespace rmw_dds_common_humble::msg::dds_;
    auto info = entities_info<ParticipantEntitiesInfo_, NodeEntitiesInfo_, Gid_>(
        participant, namespace_, name_, readers, writers);
    writer_->write(&info);
  }
}

rtps::GUID_t guid_of(const fdds::DataWriter* writer) { return writer->guid(); }

rtps::GUID_t guid_of(const fdds::DataReader* reader) { return reader->guid(); }

}  // namespace graspga::dds
