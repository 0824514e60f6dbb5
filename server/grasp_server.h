#pragma once
/// @file
/// graspga-server: the grasp engine behind the DDS action graspga/plan_grasps. Goals arrive on
/// the goal topic (or ROS 2's send_goal service), are validated and accepted or rejected, run on
/// worker threads (never in a DDS callback), stream feedback each generation, and end with a keyed
/// result that outlives the goal for a configurable expiry. Status follows ROS 2's
/// action_msgs/GoalStatusArray. Several servers share an action: each advertises its capacity on
/// the servers topic, runs the goals that name it plus its share of those that name none, and takes
/// over a lost peer's unnamed goals.

#include <functional>
#include <memory>
#include <string>

#include "core/quality/evaluator_factory.h"
#include "protocol/action_topics.h"
#include "protocol/goal_conversion.h"
#include "protocol/ros2_services.h"
#include "viz/viz_messages.h"

namespace graspga::dds {

/// Everything graspga-server is configured with.
struct ServerOptions {
  int domain = 0;
  std::string action_name = kDefaultActionName;
  std::string profile_file;  ///< Fast DDS XML profile; empty: Fast DDS's default transports.
  /// DDS-Security directory (docs/security.md); empty: unsecured. When secured, a goal's client
  /// id must be zero or its sender's, and a cancel reaches only the goals its sender submitted.
  std::string security_dir;
  int workers = 1;              ///< Goals run concurrently.
  std::size_t max_queued = 16;  ///< Accepted goals waiting for a worker; beyond: rejected.
  GoalLimits limits;
  double result_expiry_s = 600.0;  ///< Results stay readable this long after completion.
  /// At most this many finished goals are kept; beyond, the oldest results expire early, so the
  /// server's memory is bounded whatever the rate of goals.
  std::size_t max_results = 10000;
  double lease_s = 3.0;  ///< DDS lease: clients notice a dead server within this.
  /// A goal whose client participant is lost is canceled this long after; 0: it runs on.
  double orphan_grace_s = 60.0;
  /// A new server takes goals that name no server from this long after it starts, so that the
  /// servers already there have discovered it (docs/dds-contract.md, "Many servers").
  double unnamed_settle_s = 1.0;
  std::function<void(const std::string&)> log;     ///< One line per goal event; empty: silent.
  EvaluatorKind evaluator = EvaluatorKind::kFast;  ///< qhull: the reference, for checks.
  std::string health_file;  ///< If set, touched every 200 ms while serving (container health).
  /// Also serve the ROS 2 action protocol (services on rq/ and rr/ topics, docs/ros2.md) and
  /// appear as the ROS 2 node ros_node_namespace/ros_node_name.
  bool ros = true;
  RosGraphLayout ros_graph = RosGraphLayout::kJazzy;  ///< ros_discovery_info's Gid layout.
  std::string ros_node_namespace = "/";
  std::string ros_node_name = "graspga_server";
  /// What the viz topics carry for RViz2 and Foxglove (docs/ros2.md): nothing, the best grasp,
  /// or every top_k grasp at the result.
  viz::VizMode viz = viz::VizMode::kAll;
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

  /// Serves until stop(): then rejects new goals and hands the running and queued ones over to
  /// the other servers (withdrawing its advertisement, so their clients resubmit them); with no
  /// other server, cancels them and publishes their results. Waits (bounded) for readers to
  /// acknowledge, and returns.
  void run();

  /// Asks run() to finish. Thread-safe; may be called before run().
  void stop();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspga::dds
