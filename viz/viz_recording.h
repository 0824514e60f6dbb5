#pragma once
/// @file
/// A recorded run as the messages of its viz topics (viz_messages.h), serialized as ROS 2 does
/// (CDR with its encapsulation header), with the `ros2msg` schema of each type: what an MCAP
/// file of the run holds, so that Foxglove or Lichtblick replay it (docs/ros2.md, "MCAP").

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/point_set.h"
#include "core/request/run_record.h"

namespace graspga::viz {

/// One message of a recorded run.
struct VizMessage {
  std::string topic;         ///< ROS 2 name, "/graspga/plan_grasps/viz/markers".
  std::string type;          ///< "visualization_msgs/msg/MarkerArray".
  std::int64_t log_time_ns;  ///< Nanoseconds since the Unix epoch.
  std::vector<std::uint8_t> cdr;
};

/// The ROS 2 types of the viz topics, in the order of their topics: cloud, markers, poses,
/// fitness.
const std::vector<std::string>& viz_types();

/// The `ros2msg` schema of a viz type: its .msg text, then each message it uses (depth first,
/// each once) after a line of 80 '=' and `MSG: pkg/Name`, as rosbag2 writes them into MCAP.
/// @throws std::invalid_argument "no ros2msg schema for 'TYPE'" for another type.
std::string ros2msg_schema(const std::string& type);

/// The messages of a recorded run in log-time order: the point cloud at `start_ns`; at each
/// generation g of G the best grasp's markers and the generation's stats, at start + elapsed
/// g / G (records keep no time a generation; 10 ms a generation if elapsed_s is 0); at
/// start + elapsed the top_k grasps' markers (and the best grasp's hand, for a bundled hand) and
/// their poses. `goal` names the markers' namespaces (graspga/<goal>/...); topics are under
/// `action_name`'s viz/.
/// @throws std::invalid_argument if the record's num_points is not the number of `points`, or a
///         generation's best grasp indexes beyond them.
std::vector<VizMessage> recorded_run_messages(const RunRecord& record, const PointSet& points,
                                              const std::string& goal, std::int64_t start_ns,
                                              const std::string& action_name);

}  // namespace graspga::viz
