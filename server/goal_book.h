#pragma once
/// @file
/// The goals one server holds, from acceptance until their results expire: their state, the
/// queue of those waiting for a worker, their results, and which results are due to expire.
/// Plain data with no DDS entity or thread of its own: the server's control loop and workers
/// use it under the server's lock. Ownership (which server runs a goal at which epoch) is the
/// fleet's rules' (protocol/fleet_machine.h), not the book's.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graspga.h"
#include "protocol/goal_conversion.h"
#include "protocol/status.h"
#include "protocol/uuid.h"

namespace graspga::dds {

using BookClock = std::chrono::steady_clock;

/// A goal the server knows of, from acceptance until its result expires.
struct BookGoal {
  Uuid id{};
  Uuid client_id{};
  Uuid sender{};  ///< The participant whose writer sent the goal (a cancel's scope when secured).
  builtin_interfaces::msg::dds_::Time_ stamp;  ///< When it was accepted here.
  PlanRequest request;  ///< Released when the goal ends: a finished goal keeps only its result.
  std::uint32_t epoch = 1;
  std::atomic<bool> cancel_requested{false};
  std::string
      cancel_reason;  ///< Why it was canceled (set under the server's lock before the flag).
  std::int8_t status = kStatusAccepted;
  bool terminal = false;     ///< Its work ended (its result is published, or held).
  bool withdrawn = false;    ///< Given up without a result: another server runs it.
  bool result_held = false;  ///< Its result waits for the fleet's release (after a stall).
  bool via_ros = false;      ///< Sent by ROS 2's send_goal service.
  std::optional<BookClock::time_point> orphan_deadline;  ///< Its client is gone: cancel then.
  /// The result, kept until it expires: to publish it again (a client that asks again, moves
  /// the goal back, or comes back after it was taken for gone) and for ROS 2's get_result.
  std::shared_ptr<graspga_interfaces::action::dds_::PlanGrasps_ResultMessage_> result;
  BookClock::time_point finished;
};

/// The server's goals by id, and the queue of those waiting for a worker.
class GoalBook {
 public:
  using GoalPtr = std::shared_ptr<BookGoal>;

  /// Adds an accepted goal at the back of the queue.
  void add(GoalPtr goal);
  GoalPtr find(const Uuid& id) const;
  /// The next goal for a worker, out of the queue; nullptr if none waits.
  GoalPtr next_queued();
  /// Takes a goal out of the queue; false if it was not queued.
  bool unqueue(const GoalPtr& goal);
  bool queued(const GoalPtr& goal) const;
  std::size_t queue_length() const { return queue_.size(); }
  /// Forgets a goal (its result expired, or it was withdrawn).
  void erase(const Uuid& id);

  const std::map<Uuid, GoalPtr>& goals() const { return goals_; }

  /// The ended goals whose results expire now: those that ended `expiry` ago or earlier, and
  /// beyond `max_results` ended goals the oldest (finish time, then id), so that memory stays
  /// bounded at any rate of goals. Each with true if it expired by age.
  std::vector<std::pair<Uuid, bool>> expired(BookClock::time_point now,
                                             std::chrono::duration<double> expiry,
                                             std::size_t max_results) const;

 private:
  std::map<Uuid, GoalPtr> goals_;
  std::deque<GoalPtr> queue_;
};

}  // namespace graspga::dds
