#pragma once
/// @file
/// ROS 2's services as rmw_fastrtps maps them to DDS (docs/ros2.md): topic names, QoS, the
/// pairing of a reply with its request through sample identities, and a reply writer that waits
/// for the requesting client's reply reader as rmw_fastrtps_shared_cpp's __rmw_send_response
/// does, without blocking its caller. Also the ros_discovery_info message that makes a
/// participant's endpoints a ROS 2 node. Pure wire facts: no graspga semantics here.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/SequenceNumber.h>
#include <fastdds/rtps/common/WriteParams.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace graspga::dds {

class Participant;

/// The DDS topics of one ROS 2 service `S`: rq/SRequest and rr/SReply.
struct RosServiceTopics {
  std::string request;
  std::string reply;
};

/// The three services of the ROS 2 action `action_name` (send_goal, cancel_goal, get_result
/// under <action>/_action/).
struct RosActionServices {
  RosServiceTopics send_goal;
  RosServiceTopics cancel_goal;
  RosServiceTopics get_result;
};

/// @throws std::invalid_argument if `action_name` is not a ROS 2 name (as action_topics()).
RosActionServices ros_action_services(const std::string& action_name);

/// ROS 2's default service QoS (rmw_qos_profile_services_default): reliable, volatile, keep
/// last 10.
eprosima::fastdds::dds::DataWriterQos ros_service_writer_qos();
eprosima::fastdds::dds::DataReaderQos ros_service_reader_qos();

/// A request as the server answers it: rmw_fastrtps's request header. The GUID is the client's
/// reply reader when the request's related sample identity names one (rmw_fastrtps clients
/// always do), else the request's writer; the sequence number is the request's.
struct RosRequestId {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::SequenceNumber_t sequence;
  bool operator==(const RosRequestId& other) const {
    return guid == other.guid && sequence == other.sequence;
  }
};

/// The request id of a taken request sample (rmw_fastrtps_shared_cpp's __rmw_take_request).
RosRequestId ros_request_id(const eprosima::fastdds::dds::SampleInfo& info);

/// True if `guid` names a reader: RTPS 2.2, 9.3.1.2, the entity kind's 0x04 bit.
bool is_reader_guid(const eprosima::fastrtps::rtps::GUID_t& guid);

/// The write parameters of the reply to `request`: its related sample identity is the
/// request id (rmw_fastrtps_shared_cpp's __rmw_send_response).
eprosima::fastrtps::rtps::WriteParams reply_parameters(const RosRequestId& request);

/// The write parameters of a request from a client whose reply reader is `reply_reader`
/// (rmw_fastrtps_shared_cpp's __rmw_send_request): after write(), sample_identity() holds the
/// request's own identity, whose sequence number the reply carries back.
eprosima::fastrtps::rtps::WriteParams request_parameters(
    const eprosima::fastrtps::rtps::GUID_t& reply_reader);

/// A service's reply writer. A reply to a client whose reply reader has not matched this
/// writer yet waits, for up to `max_wait`, as rmw_fastrtps's server waits (for the writer's
/// max_blocking_time) before writing; send() never blocks: flush() writes what became
/// deliverable. Thread-safe; `on_change` runs on a Fast DDS thread (must only queue).
class RosReplyWriter final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RosReplyWriter(std::function<void()> on_change = {},
                          std::chrono::milliseconds max_wait = std::chrono::seconds(5))
      : on_change_(std::move(on_change)), max_wait_(max_wait) {}

  /// The writer this listener belongs to (made with it as its listener).
  void attach(eprosima::fastdds::dds::DataWriter* writer) { writer_ = writer; }

  /// Writes `reply` (a sample of the writer's type) to `request` now if its reader has matched
  /// (or the request named no reader), else queues a copy.
  template <typename Reply>
  void send(const Reply& reply, const RosRequestId& request) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (deliverable_locked(request)) {
      write_locked(&const_cast<Reply&>(reply), request);
      return;
    }
    auto copy = std::make_shared<Reply>(reply);
    pending_.push_back(
        {request, Clock::now() + max_wait_, [copy](RosReplyWriter& self, const RosRequestId& to) {
           self.write_locked(copy.get(), to);
         }});
  }

  /// Writes the queued replies whose readers have matched; drops those that waited longer
  /// than max_wait. Returns how many were dropped.
  int flush(Clock::time_point now = Clock::now());

  /// Replies waiting for their reader.
  std::size_t pending() const;

  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;

 private:
  struct Pending {
    RosRequestId to;
    Clock::time_point deadline;
    std::function<void(RosReplyWriter&, const RosRequestId&)> write;
  };
  bool deliverable_locked(const RosRequestId& request) const;
  void write_locked(void* sample, const RosRequestId& request);

  std::function<void()> on_change_;
  std::chrono::milliseconds max_wait_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> matched_readers_;
  std::deque<Pending> pending_;
};

/// The two layouts of ros_discovery_info's Gid: 16 bytes from Iron on (Jazzy), 24 in Humble.
enum class RosGraphLayout { kJazzy, kHumble };

/// Parses "jazzy" or "humble" (ROS 2 distributions by their Gid layout; "iron", "kilted" and
/// "rolling" are jazzy's). @throws std::invalid_argument naming the accepted values.
RosGraphLayout parse_ros_graph_layout(const std::string& text);

/// Publishes on ros_discovery_info (reliable, transient local, keep last 1) that this
/// participant holds one ROS 2 node with the given readers and writers, as rmw_dds_common's
/// GraphCache announces a node. The participant must carry the user data "enclave=/;"
/// (ParticipantOptions::ros_enclave) for rmw_fastrtps to take it into its graph.
class RosNodeAnnouncer {
 public:
  RosNodeAnnouncer(Participant& participant, RosGraphLayout layout, std::string node_namespace,
                   std::string node_name);
  ~RosNodeAnnouncer();
  RosNodeAnnouncer(const RosNodeAnnouncer&) = delete;
  RosNodeAnnouncer& operator=(const RosNodeAnnouncer&) = delete;

  /// Announces the node with these endpoints (replacing what was announced).
  void publish(const std::vector<eprosima::fastrtps::rtps::GUID_t>& readers,
               const std::vector<eprosima::fastrtps::rtps::GUID_t>& writers);

  /// The GUID of the announcing writer itself (a writer of the node too, as in rmw).
  eprosima::fastrtps::rtps::GUID_t writer_guid() const;

 private:
  Participant& participant_;
  RosGraphLayout layout_;
  std::string namespace_;
  std::string name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// The DDS GUID of a writer or a reader.
eprosima::fastrtps::rtps::GUID_t guid_of(const eprosima::fastdds::dds::DataWriter* writer);
eprosima::fastrtps::rtps::GUID_t guid_of(const eprosima::fastdds::dds::DataReader* reader);

}  // namespace graspga::dds
