#pragma once
// A ROS 2 action client written from ROS 2's wire facts (docs/ros2.md), not from the server's
// code: it speaks rmw_fastrtps's service mapping with plain Fast DDS calls, as rclcpp's
// ActionClient over rmw_fastrtps would.
// - Services: rq/<action>/_action/<service>Request and rr/...Reply; the request carries the
//   client's reply-reader GUID in its related sample identity (write parameters), and a reply
//   is the client's if its related sample identity is that GUID and the request's sequence
//   number (rmw_fastrtps_shared_cpp's __rmw_send_request and __rmw_take_response).
// - QoS: services and feedback reliable, volatile, keep last 10; status reliable, transient
//   local, keep last 1.

#include <fastdds/rtps/common/WriteParams.h>

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "action_msgsPubSubTypes.h"
#include "graspgaPubSubTypes.h"

namespace graspga::testing {

namespace ros_wire {
using SendGoalRequest = graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_;
using SendGoalResponse = graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Response_;
using GetResultRequest = graspga_interfaces::action::dds_::PlanGrasps_GetResult_Request_;
using GetResultResponse = graspga_interfaces::action::dds_::PlanGrasps_GetResult_Response_;
using FeedbackMessage = graspga_interfaces::action::dds_::PlanGrasps_FeedbackMessage_;
using CancelRequest = action_msgs::srv::dds_::CancelGoal_Request_;
using CancelResponse = action_msgs::srv::dds_::CancelGoal_Response_;
using StatusArray = action_msgs::msg::dds_::GoalStatusArray_;
using Uuid = std::array<std::uint8_t, 16>;
}  // namespace ros_wire

namespace ros_detail {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

template <typename Qos>
Qos ros_qos(bool transient_local, int depth) {
  Qos qos;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind =
      transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}

/// Counts matches of one endpoint.
struct MatchCount : fdds::DataWriterListener {
  std::mutex* mutex;
  std::condition_variable* changed;
  int count = 0;
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    {
      std::lock_guard<std::mutex> lock(*mutex);
      count = status.current_count;
    }
    changed->notify_all();
  }
};

/// Takes every sample of a reader into `on_sample` and counts matched writers.
template <typename Sample>
struct Take : fdds::DataReaderListener {
  std::mutex* mutex;
  std::condition_variable* changed;
  int count = 0;
  std::function<void(Sample&&, const fdds::SampleInfo&)> on_sample;
  void on_data_available(fdds::DataReader* reader) override {
    Sample sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        std::lock_guard<std::mutex> lock(*mutex);
        on_sample(std::move(sample), info);
      }
      changed->notify_all();
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    {
      std::lock_guard<std::mutex> lock(*mutex);
      count = status.current_count;
    }
    changed->notify_all();
  }
};

}  // namespace ros_detail

class Ros2ActionClient {
 public:
  using Clock = ros_detail::Clock;

  explicit Ros2ActionClient(int domain, const std::string& action = "graspga/plan_grasps") {
    namespace fdds = eprosima::fastdds::dds;
    fdds::DomainParticipantQos qos;
    const std::string enclave = "enclave=/;";  // as rmw makes every participant
    qos.user_data().data_vec(
        std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(domain), qos);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    const std::string base = action + "/_action/";
    send_goal_.make(*this, "rq/" + base + "send_goalRequest", "rr/" + base + "send_goalReply");
    cancel_goal_.make(*this, "rq/" + base + "cancel_goalRequest",
                      "rr/" + base + "cancel_goalReply");
    get_result_.make(*this, "rq/" + base + "get_resultRequest", "rr/" + base + "get_resultReply");
    feedback_.mutex = &mutex_;
    feedback_.changed = &changed_;
    feedback_.on_sample = [this](ros_wire::FeedbackMessage&& m, const auto&) {
      feedback_messages_[m.goal_id().uuid()].push_back(std::move(m));
    };
    make_reader<graspga_interfaces::action::dds_::PlanGrasps_FeedbackMessage_PubSubType>(
        "rt/" + base + "feedback", ros_detail::ros_qos<fdds::DataReaderQos>(false, 100),
        &feedback_);
    status_.mutex = &mutex_;
    status_.changed = &changed_;
    status_.on_sample = [this](ros_wire::StatusArray&& array, const auto&) {
      for (const auto& status : array.status_list())
        statuses_[status.goal_info().goal_id().uuid()].push_back(status.status());
    };
    make_reader<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(
        "rt/" + base + "status", ros_detail::ros_qos<fdds::DataReaderQos>(true, 1), &status_);
  }

  ~Ros2ActionClient() {
    participant_->delete_contained_entities();
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(
        participant_);
  }

  /// rclcpp's wait_for_action_server: every service's request writer and reply reader, the
  /// feedback and the status readers, matched.
  /// With `servers`, waits until that many servers matched every endpoint (a ROS 2 service
  /// with several servers is a broadcast: a request sent before a server matched is not its).
  bool wait_for_action_server(std::chrono::milliseconds timeout, int servers = 1) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [this, servers] {
      return send_goal_.ready(servers) && cancel_goal_.ready(servers) &&
             get_result_.ready(servers) && feedback_.count >= servers && status_.count >= servers;
    });
  }

  std::optional<ros_wire::SendGoalResponse> send_goal(const ros_wire::SendGoalRequest& request,
                                                      std::chrono::milliseconds timeout) {
    return send_goal_.call(*this, request, timeout);
  }
  std::optional<ros_wire::CancelResponse> cancel_goal(const ros_wire::CancelRequest& request,
                                                      std::chrono::milliseconds timeout) {
    return cancel_goal_.call(*this, request, timeout);
  }
  std::optional<ros_wire::GetResultResponse> get_result(const ros_wire::Uuid& goal,
                                                        std::chrono::milliseconds timeout) {
    ros_wire::GetResultRequest request;
    request.goal_id().uuid(goal);
    return get_result_.call(*this, request, timeout);
  }

  /// Every reply a service's reader took, its own or not (a reply to another client is not
  /// this client's and must not be taken for one).
  int foreign_replies() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return send_goal_.foreign + cancel_goal_.foreign + get_result_.foreign;
  }

  /// Every send_goal reply this client took (one per goal when exactly one server answers).
  int send_goal_replies() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return send_goal_.own;
  }

  /// The GUID of the writer of the last send_goal reply taken.
  eprosima::fastrtps::rtps::GUID_t send_goal_replier() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return send_goal_.last_replier;
  }

  std::vector<ros_wire::FeedbackMessage> feedback(const ros_wire::Uuid& goal) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = feedback_messages_.find(goal);
    return found == feedback_messages_.end() ? std::vector<ros_wire::FeedbackMessage>{}
                                             : found->second;
  }

  /// The statuses the status arrays gave the goal, in order of arrival.
  std::vector<std::int8_t> statuses(const ros_wire::Uuid& goal) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = statuses_.find(goal);
    return found == statuses_.end() ? std::vector<std::int8_t>{} : found->second;
  }

  /// Waits until the goal's latest status is `status`.
  bool wait_status(const ros_wire::Uuid& goal, std::int8_t status,
                   std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      const auto found = statuses_.find(goal);
      return found != statuses_.end() && !found->second.empty() && found->second.back() == status;
    });
  }

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }

 private:
  template <typename Request, typename Response, typename RequestType, typename ResponseType>
  struct Service {
    eprosima::fastdds::dds::DataWriter* writer = nullptr;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    eprosima::fastrtps::rtps::GUID_t reader_guid;
    ros_detail::MatchCount writer_matches;
    ros_detail::Take<Response> replies;
    std::map<std::int64_t, Response> taken;  ///< This client's replies by sequence number.
    int foreign = 0;
    int own = 0;
    eprosima::fastrtps::rtps::GUID_t last_replier;

    void make(Ros2ActionClient& client, const std::string& request_topic,
              const std::string& reply_topic) {
      namespace fdds = eprosima::fastdds::dds;
      writer_matches.mutex = &client.mutex_;
      writer_matches.changed = &client.changed_;
      replies.mutex = &client.mutex_;
      replies.changed = &client.changed_;
      replies.on_sample = [this](Response&& response, const fdds::SampleInfo& info) {
        const auto& related = info.related_sample_identity;
        if (related.writer_guid() != reader_guid) {
          ++foreign;
          return;
        }
        last_replier = info.sample_identity.writer_guid();
        ++own;
        taken[sequence(related.sequence_number())] = std::move(response);
      };
      writer = client.make_writer<RequestType>(
          request_topic, ros_detail::ros_qos<fdds::DataWriterQos>(false, 10), &writer_matches);
      reader = client.make_reader<ResponseType>(
          reply_topic, ros_detail::ros_qos<fdds::DataReaderQos>(false, 10), &replies);
      reader_guid = reader->guid();
    }

    bool ready(int servers) const {
      return writer_matches.count >= servers && replies.count >= servers;
    }

    static std::int64_t sequence(const eprosima::fastrtps::rtps::SequenceNumber_t& number) {
      return (static_cast<std::int64_t>(number.high) << 32) | number.low;
    }

    std::optional<Response> call(Ros2ActionClient& client, const Request& request,
                                 std::chrono::milliseconds timeout) {
      eprosima::fastrtps::rtps::WriteParams params;
      params.related_sample_identity().writer_guid() = reader_guid;
      if (!writer->write(const_cast<Request*>(&request), params)) return std::nullopt;
      const std::int64_t number = sequence(params.sample_identity().sequence_number());
      std::unique_lock<std::mutex> lock(client.mutex_);
      if (!client.changed_.wait_for(lock, timeout, [&] { return taken.count(number) > 0; }))
        return std::nullopt;
      Response response = std::move(taken[number]);
      taken.erase(number);
      return response;
    }
  };

  template <typename PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    type.register_type(participant_);
    return participant_->create_topic(name, type.get_type_name(),
                                      eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  }
  template <typename PubSubType>
  eprosima::fastdds::dds::DataWriter* make_writer(
      const std::string& name, const eprosima::fastdds::dds::DataWriterQos& qos,
      eprosima::fastdds::dds::DataWriterListener* listener) {
    return publisher_->create_datawriter(topic<PubSubType>(name), qos, listener);
  }
  template <typename PubSubType>
  eprosima::fastdds::dds::DataReader* make_reader(
      const std::string& name, const eprosima::fastdds::dds::DataReaderQos& qos,
      eprosima::fastdds::dds::DataReaderListener* listener) {
    return subscriber_->create_datareader(topic<PubSubType>(name), qos, listener);
  }

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  Service<ros_wire::SendGoalRequest, ros_wire::SendGoalResponse,
          graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_PubSubType,
          graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Response_PubSubType>
      send_goal_;
  Service<ros_wire::CancelRequest, ros_wire::CancelResponse,
          action_msgs::srv::dds_::CancelGoal_Request_PubSubType,
          action_msgs::srv::dds_::CancelGoal_Response_PubSubType>
      cancel_goal_;
  Service<ros_wire::GetResultRequest, ros_wire::GetResultResponse,
          graspga_interfaces::action::dds_::PlanGrasps_GetResult_Request_PubSubType,
          graspga_interfaces::action::dds_::PlanGrasps_GetResult_Response_PubSubType>
      get_result_;
  ros_detail::Take<ros_wire::FeedbackMessage> feedback_;
  ros_detail::Take<ros_wire::StatusArray> status_;
  std::map<ros_wire::Uuid, std::vector<ros_wire::FeedbackMessage>> feedback_messages_;
  std::map<ros_wire::Uuid, std::vector<std::int8_t>> statuses_;
};

}  // namespace graspga::testing
