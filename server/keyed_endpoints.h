#pragma once
/// @file
/// The server's end of graspga's keyed contract (docs/dds-contract.md, "Names"): the goal and
/// cancel readers, the goal-event, result, cancel-reply, feedback, status and server-state
/// writers, the directory of the other servers, and each client's own pair of goal-event and
/// result writers in its partition (made when its participant is found, so that its first goal
/// is answered as fast as later ones; given up a while after it is lost; made again if it comes
/// back). Only entities and writes: what to write is the server's.

#include <array>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "action_msgsPubSubTypes.h"
#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/fleet.h"
#include "protocol/participant.h"
#include "protocol/take_listener.h"

namespace graspga::dds {

namespace wire_action = ::graspga_interfaces::action::dds_;

/// Remembers the participants whose feedback readers the feedback writer has matched, so a goal
/// starts only once its client will hear its feedback (discovery is not symmetric in time: the
/// client may see the server's writer before the server sees the client's reader).
class FeedbackReaders final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  using Prefix = std::array<std::uint8_t, 12>;
  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;
  /// Waits until a reader of the participant `prefix` has matched, or the timeout passes.
  bool wait_for(const Prefix& prefix, std::chrono::milliseconds timeout);

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<Prefix> seen_;
};

class KeyedEndpoints {
 public:
  using GoalCallback = std::function<void(wire_action::PlanGrasps_SendGoal_Request_&&,
                                          const eprosima::fastdds::dds::SampleInfo&)>;
  using CancelCallback =
      std::function<void(wire::CancelRequest_&&, const eprosima::fastdds::dds::SampleInfo&)>;

  /// Makes every writer, then the readers (whose callbacks run on Fast DDS threads and must
  /// only queue). `on_server` hears the other servers' states and departures.
  KeyedEndpoints(Participant& participant, const ActionTopics& topics, GoalCallback on_goal,
                 CancelCallback on_cancel, ServerDirectory::Callback on_server);

  /// Writes a goal's acceptance or rejection in its client's partition.
  void publish_event(const wire::GoalEvent_& event);
  /// Writes a result in its client's partition, as the first sample of its instance (see the
  /// source: Fast DDS keeps a copy of the payload that creates an instance).
  void publish_result(wire_action::PlanGrasps_ResultMessage_& result);
  /// Disposes and unregisters a goal's event and result where its client's samples go now.
  void expire(const Uuid& goal_id, const Uuid& client_id);
  void publish_cancel_reply(wire::CancelReply_& reply);
  void publish_feedback(wire_action::PlanGrasps_FeedbackMessage_& feedback);
  void publish_status(action_msgs::msg::dds_::GoalStatusArray_& status);
  void write_state(wire::ServerState_& state);
  void dispose_state(const Uuid& server_id);
  bool wait_for_feedback_reader(const FeedbackReaders::Prefix& prefix,
                                std::chrono::milliseconds timeout);

  /// Makes `client`'s own writers now (it was just found), unless it is zero or retired.
  void prepare_client(const Uuid& client);
  /// Deletes `client`'s own writers: its later samples go to the shared writers, and new
  /// clients are not sent its writers' discovery data. True if it had writers.
  bool retire_client(const Uuid& client);
  /// Undoes retire_client(): the client's samples go to its own writers again.
  void restore_client(const Uuid& client);
  bool retired(const Uuid& client) const { return retired_.count(client) != 0; }
  /// Forgets a retired client once nothing of it is kept.
  void forget_retired(const Uuid& client) { retired_.erase(client); }

  /// Waits (up to `bound` for each) for the readers to acknowledge the result, status, goal
  /// event and state writers, and up to `bound` in all for the clients' own writers.
  void wait_for_acknowledgments(std::chrono::seconds bound);

  eprosima::fastdds::dds::DataWriter* feedback_writer() const { return feedback_writer_; }
  eprosima::fastdds::dds::DataWriter* status_writer() const { return status_writer_; }
  const ServerDirectory& directory() const { return directory_; }

 private:
  struct ClientWriters {
    eprosima::fastdds::dds::DataWriter* event = nullptr;
    eprosima::fastdds::dds::DataWriter* result = nullptr;
  };
  /// The writers for `client`'s samples: its own, made the first time; the shared ones, in the
  /// default partition, for a zero id or a retired client. With DDS-Security a retired client's
  /// samples go to its identity's shared writers instead, in "graspga.client.<the 12 hex digits
  /// of its identity>.gone", which only that identity may read.
  ClientWriters writers_for(const Uuid& client);

  Participant& participant_;
  ActionTopics topics_;
  TakeListener<wire_action::PlanGrasps_SendGoal_Request_> goal_listener_;
  TakeListener<wire::CancelRequest_> cancel_listener_;
  ServerDirectory directory_;
  FeedbackReaders feedback_readers_;
  eprosima::fastdds::dds::DataWriter* goal_event_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* cancel_reply_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* feedback_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* result_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* state_writer_ = nullptr;
  std::map<Uuid, ClientWriters> client_writers_;
  std::map<std::string, ClientWriters>
      identity_writers_;  ///< Secured: gone clients', by partition.
  std::set<Uuid> retired_;
};

}  // namespace graspga::dds
