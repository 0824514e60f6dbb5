#include "server/keyed_endpoints.h"

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;

void FeedbackReaders::on_publication_matched(fdds::DataWriter*,
                                             const fdds::PublicationMatchedStatus& status) {
  if (status.current_count_change <= 0) return;
  Prefix prefix{};
  for (std::size_t i = 0; i < prefix.size(); ++i)
    prefix[i] = status.last_subscription_handle.value[i];
  {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.insert(prefix);
  }
  changed_.notify_all();
}

bool FeedbackReaders::wait_for(const Prefix& prefix, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return seen_.count(prefix) != 0; });
}

KeyedEndpoints::KeyedEndpoints(Participant& participant, const ActionTopics& topics,
                               GoalCallback on_goal, CancelCallback on_cancel,
                               ServerDirectory::Callback on_server)
    : participant_(participant),
      topics_(topics),
      goal_listener_(std::move(on_goal)),
      cancel_listener_(std::move(on_cancel)),
      directory_(std::move(on_server)) {
  using namespace graspga_interfaces::action::dds_;
  using namespace graspga_interfaces::msg::dds_;
  auto& p = participant_;
  goal_event_writer_ =
      p.writer(p.topic<GoalEvent_PubSubType>(topics_.goal_event), writer_qos(TopicKind::kEvent));
  cancel_reply_writer_ = p.writer(p.topic<CancelReply_PubSubType>(topics_.cancel_reply),
                                  writer_qos(TopicKind::kEvent));
  feedback_writer_ = p.writer(p.topic<PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
                              writer_qos(TopicKind::kFeedback), &feedback_readers_);
  status_writer_ =
      p.writer(p.topic<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(topics_.status),
               writer_qos(TopicKind::kStatus));
  result_writer_ = p.writer(p.topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
                            writer_qos(TopicKind::kResult));
  state_writer_ =
      p.writer(p.topic<ServerState_PubSubType>(topics_.servers), writer_qos(TopicKind::kEvent));
  p.reader(p.topic<ServerState_PubSubType>(topics_.servers), reader_qos(TopicKind::kEvent),
           &directory_);
  p.reader(p.topic<PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
           reader_qos(TopicKind::kRequest), &goal_listener_);
  p.reader(p.topic<CancelRequest_PubSubType>(topics_.cancel), reader_qos(TopicKind::kRequest),
           &cancel_listener_);
}

KeyedEndpoints::ClientWriters KeyedEndpoints::writers_for(const Uuid& client) {
  auto make = [&](ClientWriters& writers, const std::string& partition_name) {
    using namespace graspga_interfaces::action::dds_;
    const std::vector<std::string> partition{partition_name};
    writers.event =
        participant_.writer(participant_.topic<wire::GoalEvent_PubSubType>(topics_.goal_event),
                            writer_qos(TopicKind::kEvent), nullptr, partition);
    writers.result =
        participant_.writer(participant_.topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
                            writer_qos(TopicKind::kResult), nullptr, partition);
  };
  if (is_zero(client)) return {goal_event_writer_, result_writer_};
  if (retired_.count(client)) {
    if (!participant_.secured()) return {goal_event_writer_, result_writer_};
    const std::string pattern = readable_client_partitions(true, client).front();
    const std::string gone = pattern.substr(0, pattern.size() - 1) + ".gone";
    auto& writers = identity_writers_[gone];
    if (writers.event == nullptr) make(writers, gone);
    return writers;
  }
  auto& writers = client_writers_[client];
  if (writers.event == nullptr) make(writers, client_partition(client));
  return writers;
}

void KeyedEndpoints::prepare_client(const Uuid& client) { writers_for(client); }

void KeyedEndpoints::publish_event(const wire::GoalEvent_& event) {
  // DataWriter::write takes void* but only serializes the sample.
  writers_for(event.client_id().uuid()).event->write(const_cast<wire::GoalEvent_*>(&event));
}

void KeyedEndpoints::publish_result(wire_action::PlanGrasps_ResultMessage_& result) {
  // The instance is registered first with a sample holding only the key, because Fast DDS 2.9
  // keeps a copy of the payload that creates an instance for as long as the instance lives:
  // written straight away, every retained result was held twice.
  fdds::DataWriter* writer = writers_for(result.client_id().uuid()).result;
  wire_action::PlanGrasps_ResultMessage_ key;
  key.goal_id(result.goal_id());
  writer->register_instance(&key);
  writer->write(&result);
}

namespace {

void dispose_in(fdds::DataWriter* event_writer, fdds::DataWriter* result_writer,
                const Uuid& goal_id) {
  wire_action::PlanGrasps_ResultMessage_ key;
  key.goal_id().uuid(goal_id);
  result_writer->dispose(&key, fdds::HANDLE_NIL);
  result_writer->unregister_instance(&key, fdds::HANDLE_NIL);
  wire::GoalEvent_ event_key;
  event_key.goal_id().uuid(goal_id);
  event_writer->dispose(&event_key, fdds::HANDLE_NIL);
  event_writer->unregister_instance(&event_key, fdds::HANDLE_NIL);
}

}  // namespace

void KeyedEndpoints::expire(const Uuid& goal_id, const Uuid& client_id) {
  const ClientWriters writers = writers_for(client_id);
  dispose_in(writers.event, writers.result, goal_id);
}

void KeyedEndpoints::publish_cancel_reply(wire::CancelReply_& reply) {
  cancel_reply_writer_->write(&reply);
}

void KeyedEndpoints::publish_feedback(wire_action::PlanGrasps_FeedbackMessage_& feedback) {
  feedback_writer_->write(&feedback);
}

void KeyedEndpoints::publish_status(action_msgs::msg::dds_::GoalStatusArray_& status) {
  status_writer_->write(&status);
}

void KeyedEndpoints::write_state(wire::ServerState_& state) { state_writer_->write(&state); }

void KeyedEndpoints::dispose_state(const Uuid& server_id) {
  wire::ServerState_ key;
  key.server_id().uuid(server_id);
  state_writer_->dispose(&key, fdds::HANDLE_NIL);
}

bool KeyedEndpoints::wait_for_feedback_reader(const FeedbackReaders::Prefix& prefix,
                                              std::chrono::milliseconds timeout) {
  return feedback_readers_.wait_for(prefix, timeout);
}

bool KeyedEndpoints::retire_client(const Uuid& client) {
  retired_.insert(client);
  const auto found = client_writers_.find(client);
  if (found == client_writers_.end()) return false;
  participant_.delete_writer(found->second.event);
  participant_.delete_writer(found->second.result);
  client_writers_.erase(found);
  return true;
}

void KeyedEndpoints::restore_client(const Uuid& client) { retired_.erase(client); }

void KeyedEndpoints::wait_for_acknowledgments(std::chrono::seconds bound) {
  const eprosima::fastrtps::Duration_t each(static_cast<std::int32_t>(bound.count()), 0);
  for (auto* writer : {result_writer_, status_writer_, goal_event_writer_, state_writer_})
    writer->wait_for_acknowledgments(each);
  const auto deadline = std::chrono::steady_clock::now() + bound;  // all clients' writers
  std::vector<fdds::DataWriter*> writers;
  for (auto& [client, pair] : client_writers_)
    writers.insert(writers.end(), {pair.result, pair.event});
  for (auto& [partition, pair] : identity_writers_)
    writers.insert(writers.end(), {pair.result, pair.event});
  for (auto* writer : writers) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) return;
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(left));
  }
}

}  // namespace graspga::dds
