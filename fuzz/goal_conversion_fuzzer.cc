// libFuzzer target: goal conversion fed serialized bytes, as a server gets them off the wire.
// The first byte picks the sample: a goal (to_plan_request, what decides acceptance), or a
// result message and a feedback message (what a client turns into a run record).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "graspgaPubSubTypes.h"
#include "protocol/goal_conversion.h"
#include "protocol/participant.h"

namespace {

namespace action = graspga_interfaces::action::dds_;

template <typename PubSubType, typename Sample>
bool deserialize(const std::uint8_t* data, std::size_t size, Sample& sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  graspga::dds::CheckedPubSubType<PubSubType> type;  // as every graspga reader takes samples
  return type.deserialize(&payload, &sample);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t kind = data[0] % 3;
  ++data;
  --size;
  try {
    if (kind == 0) {
      action::PlanGrasps_SendGoal_Request_ request;
      if (!deserialize<action::PlanGrasps_SendGoal_Request_PubSubType>(data, size, request)) {
        return 0;
      }
      graspga::dds::GoalLimits limits;
      limits.max_points = 20'000;
      graspga::dds::goal_field_values(request.goal());
      graspga::dds::to_plan_request(request.goal(), limits);
    } else if (kind == 1) {
      action::PlanGrasps_ResultMessage_ message;
      if (!deserialize<action::PlanGrasps_ResultMessage_PubSubType>(data, size, message)) {
        return 0;
      }
      const graspga::dds::GoalSummary goal{"object", "fuzz", 100, graspga::PlanParameters{}};
      graspga::dds::run_record_from_result(goal, message.result(), false);
    } else {
      action::PlanGrasps_FeedbackMessage_ message;
      if (!deserialize<action::PlanGrasps_FeedbackMessage_PubSubType>(data, size, message)) {
        return 0;
      }
      graspga::dds::from_wire_grasp(message.feedback().best_grasp());
    }
  } catch (const std::invalid_argument&) {
    // Rejected with a reason (FieldError is one).
  }
  return 0;
}
