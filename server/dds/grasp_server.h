#pragma once
/// @file
/// graspga-server: the grasp engine behind the DDS action graspga/plan_grasps. Goals arrive on
/// the goal topic, are validated and accepted or rejected, run on worker threads (never in a
/// DDS callback), stream feedback each generation, and end with a keyed result that outlives the
/// goal for a configurable expiry. Status follows ROS 2's action_msgs/GoalStatusArray.

#include <functional>
#include <memory>
#include <string>

#include "core/evaluator_factory.h"
#include "protocol/action_topics.h"
#include "protocol/goal_conversion.h"

namespace graspga::dds {

/// Everything graspga-server is configured with.
struct ServerOptions {
  int domain = 0;
  std::string action_name = kDefaultActionName;
  std::string profile_file;     ///< Fast DDS XML profile; empty: Fast DDS's default transports.
  int workers = 1;              ///< Goals run concurrently.
  std::size_t max_queued = 16;  ///< Accepted goals waiting for a worker; beyond: rejected.
  GoalLimits limits;
  double result_expiry_s = 600.0;  ///< Results stay readable this long after completion.
  double lease_s = 3.0;            ///< DDS lease: clients notice a dead server within this.
  std::function<void(const std::string&)> log;     ///< One line per goal event; empty: silent.
  EvaluatorKind evaluator = EvaluatorKind::kFast;  ///< qhull: the reference, for checks.
  std::string health_file;  ///< If set, touched every 200 ms while serving (container health).
};

/// The running service. Create, then run() on one thread and stop() from another.
class GraspServer {
 public:
  /// Creates the participant and every topic, writer and reader.
  /// @throws std::runtime_error if the DDS entities cannot be created,
  ///         std::invalid_argument for a bad action name.
  explicit GraspServer(ServerOptions options);
  ~GraspServer();
  GraspServer(const GraspServer&) = delete;
  GraspServer& operator=(const GraspServer&) = delete;

  /// Serves until stop(): then rejects new goals, cancels the running and queued ones, publishes
  /// their results, waits (bounded) for readers to acknowledge them, and returns.
  void run();

  /// Asks run() to finish. Thread-safe; may be called before run().
  void stop();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspga::dds
