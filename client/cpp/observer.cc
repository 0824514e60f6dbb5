#include "observer.h"

#include <condition_variable>
#include <deque>
#include <mutex>

#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "protocol/take_listener.h"

namespace graspga::client {

namespace wire = ::graspga_interfaces::msg::dds_;
namespace wire_action = ::graspga_interfaces::action::dds_;

class Observer::Impl {
 public:
  Impl(int domain, const std::string& action_name, const dds::ParticipantOptions& options)
      : topics_(dds::action_topics(action_name)),
        participant_(std::make_unique<dds::Participant>(domain, "graspga_observer", options)),
        goal_listener_(
            [this](wire_action::PlanGrasps_SendGoal_Request_&& m) { push(std::move(m)); }),
        event_listener_([this](wire::GoalEvent_&& m) { push(std::move(m)); }),
        status_listener_(
            [this](action_msgs::msg::dds_::GoalStatusArray_&& m) { push(std::move(m)); },
            [this](int writers) {
              std::lock_guard<std::mutex> lock(mutex_);
              status_writers_ = writers;  // one status writer per server
            }),
        feedback_listener_(
            [this](wire_action::PlanGrasps_FeedbackMessage_&& m) { push(std::move(m)); }),
        result_listener_(
            [this](wire_action::PlanGrasps_ResultMessage_&& m) { push(std::move(m)); }),
        directory_([this](const dds::ServerDirectory::Change& change) { push(change); }) {
    read(participant_->topic<wire::ServerState_PubSubType>(topics_.servers),
         dds::reader_qos(dds::TopicKind::kEvent), &directory_);
    read(participant_->topic<wire_action::PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
         dds::reader_qos(dds::TopicKind::kRequest), &goal_listener_);
    // Every client's events and results: the default partition and every client's own.
    const std::vector<std::string> every{"", dds::kEveryClientPartition};
    read(participant_->topic<wire::GoalEvent_PubSubType>(topics_.goal_event),
         dds::reader_qos(dds::TopicKind::kEvent), &event_listener_, every);
    read(participant_->topic<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(topics_.status),
         dds::reader_qos(dds::TopicKind::kStatus), &status_listener_);
    read(participant_->topic<wire_action::PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
         dds::reader_qos(dds::TopicKind::kFeedback), &feedback_listener_);
    read(participant_->topic<wire_action::PlanGrasps_ResultMessage_PubSubType>(topics_.result),
         dds::reader_qos(dds::TopicKind::kResult), &result_listener_, every);
  }

  /// A reader on `topic`; when secured, a topic the permissions deny is left out.
  void read(eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataReaderQos& qos,
            eprosima::fastdds::dds::DataReaderListener* listener,
            const std::vector<std::string>& partitions = {}) {
    try {
      participant_->reader(topic, qos, listener, partitions);
      readable_.push_back(topic->get_name());
    } catch (const dds::SecurityError&) {
      if (!participant_->secured()) throw;
    }
  }

  std::vector<std::string> readable_topics() const { return readable_; }

  ~Impl() { participant_.reset(); }  // waits for callbacks in flight, before the listeners go

  template <typename Message>
  void push(Message&& message) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      events_.push_back(ObservedEvent{std::decay_t<Message>(std::forward<Message>(message))});
    }
    changed_.notify_all();
  }

  std::optional<ObservedEvent> next(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!changed_.wait_for(lock, timeout, [this] { return !events_.empty(); })) return std::nullopt;
    ObservedEvent event = std::move(events_.front());
    events_.pop_front();
    return event;
  }

  bool server_available() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_writers_ > 0;
  }

  std::vector<wire::ServerState_> servers() const { return directory_.servers(); }

 private:
  dds::ActionTopics topics_;
  std::unique_ptr<dds::Participant> participant_;
  std::vector<std::string> readable_;
  dds::TakeListener<wire_action::PlanGrasps_SendGoal_Request_> goal_listener_;
  dds::TakeListener<wire::GoalEvent_> event_listener_;
  dds::TakeListener<action_msgs::msg::dds_::GoalStatusArray_> status_listener_;
  dds::TakeListener<wire_action::PlanGrasps_FeedbackMessage_> feedback_listener_;
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> result_listener_;
  dds::ServerDirectory directory_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<ObservedEvent> events_;
  int status_writers_ = 0;
};

Observer::Observer(int domain, const std::string& action_name, const std::string& profile_file,
                   const std::string& security_dir)
    : impl_(std::make_unique<Impl>(domain, action_name,
                                   dds::ParticipantOptions{profile_file, security_dir})) {}

std::vector<std::string> Observer::readable_topics() const { return impl_->readable_topics(); }
Observer::~Observer() = default;
std::optional<ObservedEvent> Observer::next(std::chrono::milliseconds timeout) {
  return impl_->next(timeout);
}
bool Observer::server_available() const { return impl_->server_available(); }
std::vector<wire::ServerState_> Observer::servers() const { return impl_->servers(); }

}  // namespace graspga::client
