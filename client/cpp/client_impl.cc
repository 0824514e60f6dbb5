#include "client_impl.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace graspga::client {

Client::Impl::Impl(int domain, const std::string& action_name,
                   const dds::ParticipantOptions& options)
    : domain_(domain),
      action_name_(action_name),
      participant_options_(options),
      topics_(dds::action_topics(action_name)),
      participant_(std::make_unique<dds::Participant>(domain, "graspga_client", options)),
      // The goal-event and result readers match a server's writers for this client's
      // partition: they do not say whether a server is there, but wait_for_server() waits a
      // little for them, so that the first goal's answer need not wait for their discovery.
      event_listener_([this](wire::GoalEvent_&& e) { enqueue(std::move(e)); },
                      own_writers(own_event_writers_)),
      feedback_listener_([this](wire_action::PlanGrasps_FeedbackMessage_&& f,
                                const fdds::SampleInfo& info) { on_feedback(std::move(f), info); },
                         matched(kFeedback)),
      status_listener_([this](action_msgs::msg::dds_::GoalStatusArray_&& s,
                              const fdds::SampleInfo& info) { on_status(s, info); },
                       matched(kStatus)),
      result_listener_(
          [this](wire_action::PlanGrasps_ResultMessage_&& r) { enqueue(std::move(r)); },
          own_writers(own_result_writers_)),
      cancel_reply_listener_([this](wire::CancelReply_&& r) { on_cancel_reply(std::move(r)); },
                             matched(kCancelReply)),
      goal_writer_listener_([this](int count) {
        matched(kGoalWriter)(count);
        enqueue(MatchInput{});
      }),
      cancel_writer_listener_(matched(kCancelWriter)),
      directory_([this](const dds::ServerDirectory::Change& change) { enqueue(change); }) {
  using namespace wire_action;
  using namespace wire;
  goal_writer_ = participant_->writer(
      participant_->topic<PlanGrasps_SendGoal_Request_PubSubType>(topics_.goal),
      dds::writer_qos(dds::TopicKind::kRequest), &goal_writer_listener_);
  cancel_writer_ =
      participant_->writer(participant_->topic<CancelRequest_PubSubType>(topics_.cancel),
                           dds::writer_qos(dds::TopicKind::kRequest), &cancel_writer_listener_);
  // This client's goals' events and results only: servers write them in its partition, so
  // what a new client receives does not grow with other clients' stored results.
  const std::vector<std::string> mine{
      dds::client_partition(dds::participant_id(participant_->guid_prefix()))};
  participant_->reader(participant_->topic<GoalEvent_PubSubType>(topics_.goal_event),
                       dds::reader_qos(dds::TopicKind::kEvent), &event_listener_, mine);
  participant_->reader(participant_->topic<PlanGrasps_FeedbackMessage_PubSubType>(topics_.feedback),
                       dds::reader_qos(dds::TopicKind::kFeedback), &feedback_listener_);
  participant_->reader(
      participant_->topic<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(topics_.status),
      dds::reader_qos(dds::TopicKind::kStatus), &status_listener_);
  participant_->reader(participant_->topic<PlanGrasps_ResultMessage_PubSubType>(topics_.result),
                       dds::reader_qos(dds::TopicKind::kResult), &result_listener_, mine);
  participant_->reader(participant_->topic<CancelReply_PubSubType>(topics_.cancel_reply),
                       dds::reader_qos(dds::TopicKind::kEvent), &cancel_reply_listener_);
  participant_->reader(participant_->topic<ServerState_PubSubType>(topics_.servers),
                       dds::reader_qos(dds::TopicKind::kEvent), &directory_);
  dispatcher_ = std::thread([this] { dispatch(); });
  // Once everything it reaches exists; discovery only (no status: data goes to the readers).
  participant_->get()->set_listener(&watch_, fdds::StatusMask::none());
}

Client::Impl::~Impl() {
  // The dispatcher first: it writes goals and cancels on the entities (a resend, a failover),
  // so they must outlive it. Listener callbacks still in flight only queue inputs under
  // mutex_, which stays valid until the entities are deleted below.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  dispatcher_.join();
  // Deleting the entities waits for the callbacks in flight, which use the listeners and the
  // state below.
  {
    std::lock_guard<std::mutex> lock(attach_mutex_);
    attach_participant_.reset();
  }
  participant_.reset();
}

bool Client::Impl::wait_for_server(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  // Every server has one status writer: wait (a little) until each of those has advertised
  // itself, so that the first goal already chooses among all of them.
  const auto start = Clock::now();
  if (!changed_.wait_for(lock, timeout, [this] { return all_matched_locked(); })) return false;
  const auto left =
      timeout - std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  changed_.wait_for(lock, std::min<Clock::duration>(left, std::chrono::seconds(1)), [this] {
    const int servers = static_cast<int>(directory_.servers().size());
    return servers >= matched_[kStatus] && own_event_writers_ >= servers &&
           own_result_writers_ >= servers;
  });
  return true;
}

std::function<void(int)> Client::Impl::own_writers(int& count) {
  return [this, &count](int writers) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count = writers;
    }
    changed_.notify_all();
  };
}

bool Client::Impl::server_available() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return all_matched_locked();
}

std::string Client::Impl::discovery_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::to_string(participants_found_) +
         " participants found; matched: " + std::to_string(matched_[kStatus]) + " status and " +
         std::to_string(matched_[kFeedback]) + " feedback writers, " +
         std::to_string(matched_[kCancelReply]) + " cancel-reply writers, " +
         std::to_string(matched_[kGoalWriter]) + " goal and " +
         std::to_string(matched_[kCancelWriter]) + " cancel readers; " +
         std::to_string(directory_.servers().size()) + " server states";
}

bool Client::Impl::all_matched_locked() const {
  for (int count : matched_)
    if (count <= 0) return false;
  return true;
}

std::function<void(int)> Client::Impl::matched(Endpoint endpoint) {
  return [this, endpoint](int count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_[endpoint] = count;
      if (all_matched_locked()) ever_matched_ = true;
      if (!(ever_matched_ && matched_[kStatus] == 0)) {
        lost_since_ns_ = 0;
      } else if (lost_since_ns_ == 0) {
        lost_since_ns_ = Clock::now().time_since_epoch().count();
      }
    }
    changed_.notify_all();
    notify_all_goals();
  };
}

void WriterMatchListener::on_publication_matched(fdds::DataWriter*,
                                                 const fdds::PublicationMatchedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status.current_count_change > 0) {
      std::array<std::uint8_t, 12> prefix{};
      for (std::size_t i = 0; i < prefix.size(); ++i)
        prefix[i] = status.last_subscription_handle.value[i];
      readers_[status.last_subscription_handle] = dds::participant_id(prefix);
    } else if (status.current_count_change < 0) {
      readers_.erase(status.last_subscription_handle);
    }
  }
  on_matched_(status.current_count);
}

std::set<Uuid> WriterMatchListener::participants() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<Uuid> ids;
  for (const auto& [handle, id] : readers_) ids.insert(id);
  return ids;
}

void Client::Impl::check_server() const {
  const std::int64_t since = lost_since_ns_;
  if (since != 0 && Clock::now().time_since_epoch().count() - since > server_grace_ns_) {
    throw ServerLost(
        "lost the graspga server (action " + action_name_ + ", domain " + std::to_string(domain_) +
        "): it stopped or is unreachable, and no server " + "came back within " +
        std::to_string(static_cast<long long>(server_grace_ns_ / 1'000'000'000)) + " s");
  }
}

// --- goals ----------------------------------------------------------------------------------

// --- what arrives ---------------------------------------------------------------------------

void Client::Impl::enqueue(Input&& input) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    inbox_.push_back(std::move(input));
  }
  changed_.notify_all();
}

void Client::Impl::queue_callback(const std::shared_ptr<State>& state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    callback_queue_.push_back(state);
  }
  changed_.notify_all();
}

void Client::Impl::dispatch() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto next_tick = Clock::now();
  while (true) {
    changed_.wait_until(lock, next_tick,
                        [this] { return closing_ || !callback_queue_.empty() || !inbox_.empty(); });
    if (closing_) return;
    std::deque<Input> arrived;
    arrived.swap(inbox_);
    std::deque<std::shared_ptr<State>> callbacks;
    callbacks.swap(callback_queue_);
    lock.unlock();
    for (Input& input : arrived) handle_on_dispatcher([&] { handle(input); });
    if (Clock::now() >= next_tick) {
      std::vector<dds::DeliveryAction> actions;
      {
        std::lock_guard<std::mutex> guard(mutex_);
        actions = delivery_.on_tick(steady_now(), wall_now());
      }
      handle_on_dispatcher([&] { carry_out(actions); });
      next_tick = Clock::now() + std::chrono::milliseconds(100);
    }
    if (!arrived.empty()) notify_all_goals();
    for (auto& state : callbacks) {
      std::deque<Feedback> batch;
      std::function<void(const Feedback&)> callback;
      {
        std::lock_guard<std::mutex> goal_lock(state->mutex);
        batch.swap(state->feedback);
        callback = state->callback;
      }
      if (callback)
        for (const Feedback& f : batch) callback(f);
    }
    lock.lock();
  }
}

void Client::Impl::handle(Input& input) {
  std::vector<dds::DeliveryAction> actions;
  if (auto* change = std::get_if<dds::ServerDirectory::Change>(&input)) {
    std::lock_guard<std::mutex> lock(mutex_);
    actions =
        change->alive
            ? delivery_.on_server_state(dds::to_view(change->state), steady_now(), wall_now())
            : delivery_.on_server_lost(change->state.server_id().uuid(), steady_now(), wall_now());
  } else if (auto* lost = std::get_if<ServerLossInput>(&input)) {
    // A server whose state never reached this client is told lost by its participant.
    std::lock_guard<std::mutex> lock(mutex_);
    actions = delivery_.on_server_lost(lost->id, steady_now(), wall_now());
  } else if (std::get_if<MatchInput>(&input)) {
    const std::set<Uuid> servers = goal_writer_listener_.participants();
    std::lock_guard<std::mutex> lock(mutex_);
    actions = delivery_.on_matched(servers, steady_now(), wall_now());
  } else if (auto* event = std::get_if<wire::GoalEvent_>(&input)) {
    on_event(std::move(*event));
  } else if (auto* result = std::get_if<wire_action::PlanGrasps_ResultMessage_>(&input)) {
    on_result(std::move(*result));
  }
  carry_out(actions);
}

}  // namespace graspga::client
