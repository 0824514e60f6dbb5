#include "protocol/status.h"

#include <chrono>

namespace graspga::dds {

const char* status_name(std::int8_t status) {
  switch (status) {
    case kStatusAccepted:
      return "accepted";
    case kStatusExecuting:
      return "executing";
    case kStatusCanceling:
      return "canceling";
    case kStatusSucceeded:
      return "succeeded";
    case kStatusCanceled:
      return "canceled";
    case kStatusAborted:
      return "aborted";
  }
  return "unknown";
}

builtin_interfaces::msg::dds_::Time_ now_stamp() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(since_epoch);
  builtin_interfaces::msg::dds_::Time_ stamp;
  stamp.sec(static_cast<std::int32_t>(seconds.count()));
  stamp.nanosec(static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch - seconds).count()));
  return stamp;
}

}  // namespace graspga::dds
