#pragma once
/// @file
/// A run drawn in ROS 2's own message types for RViz2 and Foxglove (docs/ros2.md, "RViz2 and
/// Foxglove"): the object's points as a sensor_msgs/PointCloud2, grasps as
/// visualization_msgs/MarkerArray (a sphere per contact, friction pyramids, the pose's axes, a
/// text with epsilon; a hand at its joint angles), grasp poses as a geometry_msgs/PoseArray and
/// a generation's progress as graspga_interfaces/GenerationStats. Pure functions of the run's
/// data: the server publishes what they make, the recorder's MCAP export writes it.
///
/// Every length is in metres (REP 103) whatever the run's unit; every message is in the run's
/// frame_id. A goal's markers are in the namespaces `graspga/<goal>/best`,
/// `graspga/<goal>/rank_<k>` (k >= 2) and `graspga/<goal>/hand`.

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "builtin_interfaces.h"
#include "core/common/enum_names.h"
#include "core/geometry/point_set.h"
#include "core/quality/contact_model.h"
#include "core/request/run_record.h"
#include "geometry_msgs.h"
#include "graspga.h"
#include "hand/model/hand_model.h"
#include "sensor_msgs.h"
#include "visualization_msgs.h"

namespace graspga::viz {

using PointCloud2 = sensor_msgs::msg::dds_::PointCloud2_;
using Marker = visualization_msgs::msg::dds_::Marker_;
using MarkerArray = visualization_msgs::msg::dds_::MarkerArray_;
using PoseArray = geometry_msgs::msg::dds_::PoseArray_;
using GenerationStats = graspga_interfaces::msg::dds_::GenerationStats_;
using Stamp = builtin_interfaces::msg::dds_::Time_;

/// What a server publishes for its goals: nothing; the best grasp (at each feedback, and the
/// best at the result); or the best at each feedback and every top_k grasp at the result.
enum class VizMode { kOff, kBest, kAll };

/// Names of the modes, in enumerator order.
inline constexpr std::array<std::string_view, 3> kVizModeNames = {"off", "best", "all"};

/// "off", "best", "all".
std::string to_string(VizMode mode);

/// @throws std::invalid_argument "viz: 'TEXT' is not one of off, best, all".
VizMode parse_viz_mode(const std::string& text);

/// Where a goal's messages are drawn and how large.
struct VizFrame {
  std::string frame_id = "object";
  double metres_per_unit = 1.0;  ///< The run's unit in metres: messages are in metres.
  double object_size = 1.0;      ///< The object's torque scale rho, in its unit: marker sizes.
  Stamp stamp;                   ///< Every header's stamp.
};

/// The marker namespace prefix of a goal: "graspga/<goal>".
std::string goal_namespace(const std::string& goal);

/// The points with their inward normals: one row of `points.size()` points, fields x y z
/// normal_x normal_y normal_z as float32, little-endian, 24 bytes a point, dense. Without
/// normals (points.normals empty) the normal fields are 0.
PointCloud2 point_cloud(const PointSet& points, const VizFrame& frame);

/// Appends one grasp's markers to `out` in namespace `ns`: id 0 the contacts (SPHERE_LIST), 1
/// the friction pyramids of `model` (TRIANGLE_LIST, each contact's pyramid of cone_edges faces
/// opening along its inward normal), 2 the pose's axes (LINE_LIST: x red, y green, z blue), 3 a
/// TEXT_VIEW_FACING with `label`. Rank 1 is drawn strongest; higher ranks paler and more
/// transparent.
void add_grasp_markers(const GraspRecord& grasp, const ContactModel& model, const std::string& ns,
                       int rank, const std::string& label, const VizFrame& frame, MarkerArray& out);

/// Appends a hand at a grasp to `out` in namespace `ns`: one marker a collision shape of each
/// link at the configuration's joint angles (CUBE, CYLINDER, SPHERE; a mesh's convex hull as a
/// TRIANGLE_LIST), placed by the palm pose. The hand's geometry is in metres; the palm position
/// in the run's unit.
void add_hand_markers(const hand::HandModel& hand, const HandConfiguration& configuration,
                      const std::string& ns, const VizFrame& frame, MarkerArray& out);

/// A feedback's markers: the best grasp so far in `graspga/<goal>/best`.
MarkerArray progress_markers(const std::string& goal, const GraspRecord& best, int generation,
                             const ContactModel& model, const VizFrame& frame);

/// A result's markers: with kBest the best grasp, with kAll every grasp (rank k >= 2 in
/// `graspga/<goal>/rank_<k>`), and the best grasp's hand when it has one and `hand` is its model
/// (nullptr: no hand drawn). Without grasps, DELETEs of the feedback's `best` markers.
MarkerArray result_markers(const std::string& goal, const std::vector<GraspRecord>& grasps,
                           VizMode mode, const ContactModel& model, const hand::HandModel* hand,
                           const VizFrame& frame);

/// The poses of the grasps (kBest: the best only), best first, in metres.
PoseArray result_poses(const std::vector<GraspRecord>& grasps, VizMode mode, const VizFrame& frame);

/// Admits at most one event per `min_interval_s` of the times it is given (seconds, any clock
/// that does not go back): the server's limit on a goal's feedback markers.
class RateLimiter {
 public:
  explicit RateLimiter(double min_interval_s = 0.1) : min_interval_s_(min_interval_s) {}
  /// True (and counts it) if `now_s` is at least min_interval_s after the last admitted time.
  bool admit(double now_s);

 private:
  double min_interval_s_;
  bool any_ = false;
  double last_s_ = 0.0;
};

}  // namespace graspga::viz
