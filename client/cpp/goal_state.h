#pragma once
/// @file
/// What a client knows of one goal, shared between its handle (user threads) and the client's
/// listeners and dispatcher thread. Private to the client library.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "graspga_client.h"
#include "protocol/status.h"

namespace graspga::client {

struct GoalHandle::State {
  using Clock = std::chrono::steady_clock;
  std::optional<Uuid> submitter;  ///< This client's id for goals it submitted; empty if attached.
  std::mutex mutex;
  std::condition_variable changed;
  Acceptance acceptance = Acceptance::kPending;
  std::string reason;
  std::deque<Feedback> feedback;
  std::function<void(const Feedback&)> callback;
  std::optional<ResultMessage> result;
  std::int8_t status = dds::kStatusUnknown;
  /// Kept to send it again and to move it, until its result. Published without a copy (a
  /// 10^6-point goal is 48 MB) and without the lock: changed in place only while nothing but
  /// this state holds it (no write of it is under way), else replaced by a changed copy.
  std::shared_ptr<::graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_> request;
  Uuid server{};  ///< The server it was sent to or that accepted it; zero: none yet.
  std::uint32_t epoch = 1;
  std::vector<Failover> failovers;
  bool timed_out = false;
  std::string timeout_message;
  double result_timeout_s = 0.0;  ///< 0: none.
  Clock::time_point submitted = Clock::now();
};

}  // namespace graspga::client
