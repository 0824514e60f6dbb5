#pragma once
/// @file
/// The server's viz topics (docs/ros2.md, "RViz2 and Foxglove"): for every goal it runs, the
/// object's cloud once, the best grasp's markers and the generation's stats at each feedback (at
/// most 10 a second a goal), and the result's markers and poses, in ROS 2's own types
/// (viz/viz_messages.h makes them). Only writers and writes; thread-safe: workers call it.

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <map>
#include <mutex>
#include <vector>

#include "core/quality/grasp_evaluator.h"
#include "core/request/plan_parameters.h"
#include "graspga.h"
#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "protocol/uuid.h"
#include "viz/viz_messages.h"

namespace graspga::dds {

class VizPublisher {
 public:
  /// Makes the four writers (kViz QoS). `mode` must not be kOff.
  /// @throws SecurityError if the participant's permissions leave the viz topics out.
  VizPublisher(Participant& participant, const ActionTopics& topics, viz::VizMode mode);

  /// The cloud, markers, poses and fitness writers (the ROS 2 node lists them).
  std::vector<eprosima::fastdds::dds::DataWriter*> writers() const;

  /// A goal starts running on `problem` (its points with their normals, estimated or given):
  /// publishes its cloud and keeps what its markers need (the object's size is its torque scale).
  void goal_started(const Uuid& goal, const GraspProblem& problem,
                    const PlanParameters& parameters);

  /// A goal's feedback: its best grasp's markers and its stats, unless the goal published less
  /// than 0.1 s ago.
  void feedback(const Uuid& goal,
                const graspga_interfaces::action::dds_::PlanGrasps_Feedback_& feedback);

  /// A goal's result: the best grasp's markers (kBest) or every grasp's (kAll) with the best
  /// grasp's hand, and their poses. Forgets the goal.
  void result(const Uuid& goal, const graspga_interfaces::action::dds_::PlanGrasps_Result_& result);

  /// Forgets a goal that ends here without a result (another server runs it).
  void forget(const Uuid& goal);

 private:
  struct GoalView {
    viz::VizFrame frame;
    ContactModel model;
    viz::RateLimiter limiter;
  };

  viz::VizMode mode_;
  eprosima::fastdds::dds::DataWriter* cloud_ = nullptr;
  eprosima::fastdds::dds::DataWriter* markers_ = nullptr;
  eprosima::fastdds::dds::DataWriter* poses_ = nullptr;
  eprosima::fastdds::dds::DataWriter* fitness_ = nullptr;
  std::mutex mutex_;
  std::map<Uuid, GoalView> goals_;
};

}  // namespace graspga::dds
