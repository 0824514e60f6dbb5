#pragma once
/// @file
/// The client's machinery behind graspga_client.h: its DDS participant and endpoints, the
/// goals it tracks, and the dispatcher thread that feeds what arrives to the fleet's delivery
/// rules (protocol/delivery_machine.h) and carries out what they say: send a goal (again, or to
/// another server), end it. Listeners only queue; every write happens on a user thread or on
/// the dispatcher. Private to the client library.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <variant>

#include "action_msgsPubSubTypes.h"
#include "goal_state.h"
#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/delivery_machine.h"
#include "protocol/fleet.h"
#include "protocol/participant.h"
#include "protocol/take_listener.h"

namespace graspga::client {

namespace wire = ::graspga_interfaces::msg::dds_;
namespace wire_action = ::graspga_interfaces::action::dds_;
using SendGoalRequest = wire_action::PlanGrasps_SendGoal_Request_;

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

/// Seconds of the steady clock (the delivery rules' time).
inline double steady_now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
/// Seconds of the wall clock (stamps written on the wire).
inline double wall_now() { return dds::seconds_of(dds::now_stamp()); }

/// The participant of the writer of a sample.
inline Uuid writer_participant(const fdds::SampleInfo& info) {
  std::array<std::uint8_t, 12> prefix{};
  const auto& value = info.sample_identity.writer_guid().guidPrefix.value;
  std::copy(std::begin(value), std::end(value), prefix.begin());
  return dds::participant_id(prefix);
}

/// Keeps the matched remote readers of a writer, and so the participants they belong to (the
/// servers whose goal reader the goal writer has matched).
class WriterMatchListener final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterMatchListener(std::function<void(int)> on_matched)
      : on_matched_(std::move(on_matched)) {}
  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;
  /// The participants of the readers matched now.
  std::set<Uuid> participants() const;

 private:
  std::function<void(int)> on_matched_;
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, Uuid> readers_;
};

class Client::Impl {
 public:
  using State = GoalHandle::State;

  Impl(int domain, const std::string& action_name, const dds::ParticipantOptions& options);
  ~Impl();

  bool wait_for_server(std::chrono::milliseconds timeout);
  bool server_available() const;
  std::string discovery_state() const;
  std::vector<wire::ServerState_> servers() const { return directory_.servers(); }
  std::array<std::uint8_t, 12> guid_prefix() const { return participant_->guid_prefix(); }

  /// Starts tracking a goal (this client's if `submitter` is set, else an attached one).
  std::shared_ptr<State> track(const Uuid& id, std::optional<Uuid> submitter);
  /// Hands a submitted goal to the delivery rules, which send it as soon as they can.
  void submit(const std::shared_ptr<State>& state, SendGoalRequest&& request, bool name_server,
              double result_timeout_s);
  /// Starts reading every client's goal events and results, for attached goals.
  void follow_all_goals();
  std::size_t tracked_goals();
  /// The servers that hold this client's unfinished goals (who answers a cancel of them all).
  std::set<Uuid> servers_holding_goals();

  /// Sends a cancel to `server` (zero: every server) and waits for a reply from each of
  /// `repliers` (at least one reply if empty), merging them.
  CancelOutcome cancel(const Uuid& goal_id, const Uuid& client_id, const Uuid& server,
                       std::set<Uuid> repliers, std::chrono::milliseconds timeout);
  /// A cancel was asked for `goal`: it is not moved again (ends if its server is lost).
  void note_cancel(const std::shared_ptr<State>& state, const Uuid& goal);

  /// Throws ServerLost if a server had been matched and none has been for the server grace.
  /// Lock-free, so that waits holding a goal's lock may call it.
  void check_server() const;
  void set_server_grace(std::chrono::milliseconds grace) {
    server_grace_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(grace).count();
  }
  void queue_callback(const std::shared_ptr<State>& state);

 private:
  enum Endpoint { kFeedback, kStatus, kCancelReply, kGoalWriter, kCancelWriter, kEndpoints };
  struct ServerLossInput {
    Uuid id;
  };
  struct MatchInput {};
  using Input = std::variant<dds::ServerDirectory::Change, ServerLossInput, wire::GoalEvent_,
                             wire_action::PlanGrasps_ResultMessage_, MatchInput>;

  void enqueue(Input&& input);
  void dispatch();
  /// Runs `work` (an input's handling, or the delivery machine's actions) on the dispatcher
  /// thread, which nothing may leave by an exception: a goal whose write failed there is as
  /// good as lost on the wire, and the delivery machine sends it again until a server answers.
  template <typename Work>
  static void handle_on_dispatcher(Work&& work) noexcept {
    try {
      work();
    } catch (const std::exception&) {
    }
  }
  void handle(Input& input);
  /// Carries out what the delivery rules decided (never under mutex_).
  void carry_out(const std::vector<dds::DeliveryAction>& actions);
  void send_goal(const dds::DeliveryAction& action);
  void end_goal(const dds::DeliveryAction& action);
  void on_event(wire::GoalEvent_&& event);
  void on_result(wire_action::PlanGrasps_ResultMessage_&& result);
  void on_feedback(wire_action::PlanGrasps_FeedbackMessage_&& message,
                   const eprosima::fastdds::dds::SampleInfo& info);
  void on_status(const action_msgs::msg::dds_::GoalStatusArray_& array,
                 const eprosima::fastdds::dds::SampleInfo& info);
  void on_cancel_reply(wire::CancelReply_&& reply);
  void apply_attached_event(State& state, const wire::GoalEvent_& event);
  void forget_ended_locked();
  void notify_all_goals();
  std::shared_ptr<State> find(const Uuid& id);
  bool all_matched_locked() const;
  std::function<void(int)> matched(Endpoint endpoint);
  /// Keeps a count of matched writers of this client's own partition in `count`.
  std::function<void(int)> own_writers(int& count);
  void publish_goal(const SendGoalRequest& request);

  int domain_;
  std::string action_name_;
  dds::ParticipantOptions participant_options_;
  dds::ActionTopics topics_;
  std::unique_ptr<dds::Participant> participant_;
  dds::ParticipantWatch watch_{[this](const Uuid& id, bool) { enqueue(ServerLossInput{id}); },
                               [this](const Uuid&, const std::string&) { ++participants_found_; }};
  std::atomic<int> participants_found_{0};
  dds::TakeListener<wire::GoalEvent_> event_listener_;
  dds::TakeListener<wire_action::PlanGrasps_FeedbackMessage_> feedback_listener_;
  dds::TakeListener<action_msgs::msg::dds_::GoalStatusArray_> status_listener_;
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> result_listener_;
  dds::TakeListener<wire::CancelReply_> cancel_reply_listener_;
  WriterMatchListener goal_writer_listener_;
  WriterMatchListener cancel_writer_listener_;
  dds::ServerDirectory directory_;
  eprosima::fastdds::dds::DataWriter* goal_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* cancel_writer_ = nullptr;

  mutable std::mutex mutex_;  ///< Everything below (the delivery rules included).
  std::condition_variable changed_;
  dds::DeliveryMachine delivery_;
  int matched_[kEndpoints] = {};
  int own_event_writers_ = 0;  ///< Servers' writers of this client's partition, matched.
  int own_result_writers_ = 0;
  bool ever_matched_ = false;
  /// When the last server was lost (steady nanoseconds); 0 while one is matched.
  std::atomic<std::int64_t> lost_since_ns_{0};
  std::atomic<std::int64_t> server_grace_ns_{10'000'000'000};
  bool closing_ = false;
  std::map<Uuid, std::shared_ptr<State>> states_;
  std::map<Uuid, wire::GoalEvent_> orphan_events_;
  std::map<Uuid, wire_action::PlanGrasps_ResultMessage_> orphan_results_;
  std::map<Uuid, std::map<Uuid, CancelOutcome>> pending_cancels_;  ///< Replies by server.
  std::deque<Input> inbox_;
  std::deque<std::shared_ptr<State>> callback_queue_;
  std::mutex attach_mutex_;
  std::unique_ptr<dds::Participant> attach_participant_;  ///< Made at the first attach.
  dds::TakeListener<wire::GoalEvent_> attached_event_listener_{
      [this](wire::GoalEvent_&& e) { enqueue(std::move(e)); }};
  dds::TakeListener<wire_action::PlanGrasps_ResultMessage_> attached_result_listener_{
      [this](wire_action::PlanGrasps_ResultMessage_&& r) { enqueue(std::move(r)); }};
  std::thread dispatcher_;
};

}  // namespace graspga::client
