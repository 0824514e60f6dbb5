// Attached goals: following goals another client submitted, from every client's events and
// results.
#include <cmath>
#include <limits>
#include <sstream>

#include "client_impl.h"

namespace graspga::client {

void Client::Impl::follow_all_goals() {
  std::lock_guard<std::mutex> lock(attach_mutex_);
  if (attach_participant_) return;
  // Readers made on the client's own participant, once it had a reader of its own partition on
  // the same topic, missed results (Fast DDS 2.9): a second participant reads the others.
  attach_participant_ =
      std::make_unique<dds::Participant>(domain_, "graspga_client_attach", participant_options_);
  const std::vector<std::string> readable = dds::readable_client_partitions(
      attach_participant_->secured(), dds::participant_id(participant_->guid_prefix()));
  attach_participant_->reader(
      attach_participant_->topic<wire::GoalEvent_PubSubType>(topics_.goal_event),
      dds::reader_qos(dds::TopicKind::kEvent), &attached_event_listener_, readable);
  attach_participant_->reader(
      attach_participant_->topic<wire_action::PlanGrasps_ResultMessage_PubSubType>(topics_.result),
      dds::reader_qos(dds::TopicKind::kResult), &attached_result_listener_, readable);
}

void Client::Impl::apply_attached_event(State& state, const wire::GoalEvent_& event) {
  std::lock_guard<std::mutex> lock(state.mutex);
  if (state.acceptance != Acceptance::kPending || state.result) return;
  if (event.accepted()) state.server = event.server_id().uuid();
  state.acceptance = event.accepted() ? Acceptance::kAccepted : Acceptance::kRejected;
  state.reason = event.reason();
}

}  // namespace graspga::client
