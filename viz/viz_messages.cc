#include "viz/viz_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "hand/fitting/hand_kinematics.h"

namespace graspga::viz {

namespace {

namespace msg = visualization_msgs::msg::dds_;
using geometry_msgs::msg::dds_::Point_;
using std_msgs::msg::dds_::ColorRGBA_;

// visualization_msgs/Marker's type and action constants.
constexpr std::int32_t kCube = 1, kSphere = 2, kCylinder = 3, kLineList = 5, kSphereList = 7;
constexpr std::int32_t kText = 9, kTriangleList = 11, kAdd = 0, kDelete = 2;
// sensor_msgs/PointField FLOAT32.
constexpr std::uint8_t kFloat32 = 7;

// Sizes as shares of the object's size rho (its largest distance from the centroid).
constexpr double kContactDiameter = 0.05, kLineWidth = 0.006, kAxisLength = 0.25;
constexpr double kConeHeight = 0.2, kTextHeight = 0.06;

ColorRGBA_ color(float r, float g, float b, float a) {
  ColorRGBA_ c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

// A colour of rank k: rank 1 as given, each further rank 15 % nearer white and less opaque.
ColorRGBA_ ranked(ColorRGBA_ c, int rank) {
  const float fade = std::min(0.75f, 0.15f * static_cast<float>(rank - 1));
  c.r(c.r() + (1.0f - c.r()) * fade);
  c.g(c.g() + (1.0f - c.g()) * fade);
  c.b(c.b() + (1.0f - c.b()) * fade);
  c.a(c.a() * (1.0f - 0.9f * fade));
  return c;
}

Point_ point(const Eigen::Vector3d& p) {
  Point_ out;
  out.x(p.x());
  out.y(p.y());
  out.z(p.z());
  return out;
}

geometry_msgs::msg::dds_::Pose_ pose_of(const Eigen::Vector3d& position,
                                        const Eigen::Quaterniond& orientation) {
  geometry_msgs::msg::dds_::Pose_ pose;
  pose.position(point(position));
  pose.orientation().x(orientation.x());
  pose.orientation().y(orientation.y());
  pose.orientation().z(orientation.z());
  pose.orientation().w(orientation.w());
  return pose;
}

Marker new_marker(const std::string& ns, std::int32_t id, std::int32_t type,
                  const VizFrame& frame) {
  Marker marker;
  marker.header().stamp(frame.stamp);
  marker.header().frame_id(frame.frame_id);
  marker.ns(ns);
  marker.id(id);
  marker.type(type);
  marker.action(kAdd);
  marker.pose().orientation().w(1.0);  // lists: points in the header's frame
  return marker;
}

double size_in_metres(const VizFrame& frame) { return frame.object_size * frame.metres_per_unit; }

}  // namespace

std::string to_string(VizMode mode) { return enum_name(mode, kVizModeNames); }

VizMode parse_viz_mode(const std::string& text) {
  for (std::size_t i = 0; i < kVizModeNames.size(); ++i) {
    if (text == kVizModeNames[i]) return static_cast<VizMode>(i);
  }
  throw std::invalid_argument("viz: '" + text + "' is not one of off, best, all");
}

std::string goal_namespace(const std::string& goal) { return "graspga/" + goal; }

PointCloud2 point_cloud(const PointSet& points, const VizFrame& frame) {
  PointCloud2 cloud;
  cloud.header().stamp(frame.stamp);
  cloud.header().frame_id(frame.frame_id);
  const char* names[] = {"x", "y", "z", "normal_x", "normal_y", "normal_z"};
  for (std::uint32_t i = 0; i < 6; ++i) {
    sensor_msgs::msg::dds_::PointField_ field;
    field.name(names[i]);
    field.offset(4 * i);
    field.datatype(kFloat32);
    field.count(1);
    cloud.fields().push_back(field);
  }
  const auto n = static_cast<std::uint32_t>(points.size());
  constexpr std::uint32_t kPointStep = 24;
  cloud.height(1);
  cloud.width(n);
  cloud.is_bigendian(false);
  cloud.point_step(kPointStep);
  cloud.row_step(kPointStep * n);
  cloud.is_dense(true);
  std::vector<std::uint8_t>& data = cloud.data();
  data.resize(static_cast<std::size_t>(kPointStep) * n);
  const bool normals = points.normals.cols() == points.positions.cols();
  for (std::uint32_t i = 0; i < n; ++i) {
    float values[6] = {0, 0, 0, 0, 0, 0};
    for (int axis = 0; axis < 3; ++axis) {
      values[axis] = static_cast<float>(points.positions(axis, i) * frame.metres_per_unit);
      if (normals) values[3 + axis] = static_cast<float>(points.normals(axis, i));
    }
    // Little-endian as is_bigendian says: the byte order of every machine this builds on.
    std::memcpy(data.data() + static_cast<std::size_t>(kPointStep) * i, values, kPointStep);
  }
  return cloud;
}

void add_grasp_markers(const GraspRecord& grasp, const ContactModel& model, const std::string& ns,
                       int rank, const std::string& label, const VizFrame& frame,
                       MarkerArray& out) {
  const double size = size_in_metres(frame);
  const double to_m = frame.metres_per_unit;
  Marker contacts = new_marker(ns, 0, kSphereList, frame);
  const double diameter = kContactDiameter * size;
  contacts.scale().x(diameter);
  contacts.scale().y(diameter);
  contacts.scale().z(diameter);
  contacts.color(ranked(color(1.0f, 0.42f, 0.08f, 1.0f), rank));
  Marker cones = new_marker(ns, 1, kTriangleList, frame);
  cones.scale().x(1.0);
  cones.scale().y(1.0);
  cones.scale().z(1.0);
  cones.color(ranked(color(0.15f, 0.65f, 0.95f, 0.45f), rank));
  Eigen::Matrix3Xd edges;
  const double height = kConeHeight * size;
  for (std::size_t c = 0; c < grasp.contacts.size(); ++c) {
    const Eigen::Vector3d apex = grasp.contacts[c] * to_m;
    contacts.points().push_back(point(apex));
    friction_cone_edges(grasp.normals[c], model.friction_coefficient(), model.cone_edges, edges);
    // Each edge has normal component 1: scaled by the height, the pyramid is that tall.
    for (Eigen::Index j = 0; j < edges.cols(); ++j) {
      const Eigen::Index next = (j + 1) % edges.cols();
      cones.points().push_back(point(apex));
      cones.points().push_back(point(apex + height * edges.col(j)));
      cones.points().push_back(point(apex + height * edges.col(next)));
    }
  }
  Marker axes = new_marker(ns, 2, kLineList, frame);
  axes.scale().x(kLineWidth * size * (rank == 1 ? 1.5 : 1.0));
  const Eigen::Vector3d origin = grasp.pose.position * to_m;
  const Eigen::Matrix3d rotation = grasp.pose.orientation.normalized().toRotationMatrix();
  const float alpha = ranked(color(0, 0, 0, 1), rank).a();
  for (int axis = 0; axis < 3; ++axis) {
    axes.points().push_back(point(origin));
    axes.points().push_back(point(origin + kAxisLength * size * rotation.col(axis)));
    const ColorRGBA_ c = color(axis == 0, axis == 1, axis == 2, alpha);
    axes.colors().push_back(c);
    axes.colors().push_back(c);
  }
  Marker text = new_marker(ns, 3, kText, frame);
  text.pose().position(point(origin + 1.2 * kAxisLength * size * rotation.col(2)));
  text.scale().z(kTextHeight * size);
  text.color(ranked(color(1, 1, 1, 1), rank));
  text.text(label);
  for (Marker* marker : {&contacts, &cones, &axes, &text}) out.markers().push_back(*marker);
}

void add_hand_markers(const hand::HandModel& hand, const HandConfiguration& configuration,
                      const std::string& ns, const VizFrame& frame, MarkerArray& out) {
  hand::HandKinematics kinematics(hand);
  Eigen::VectorXd joints = hand.open_pose();
  for (std::size_t j = 0; j < configuration.joint_names.size(); ++j) {
    for (std::size_t k = 0; k < hand.joints().size(); ++k) {
      if (hand.joints()[k].name == configuration.joint_names[j] &&
          j < configuration.joint_positions.size())
        joints(static_cast<Eigen::Index>(k)) = configuration.joint_positions[j];
    }
  }
  std::vector<Eigen::Isometry3d> frames;
  kinematics.link_frames(joints, frames);
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  palm.linear() = configuration.palm.orientation.normalized().toRotationMatrix();
  palm.translation() = configuration.palm.position * frame.metres_per_unit;
  // See-through, so that the contacts it closes on stay in view.
  const ColorRGBA_ grey = color(0.62f, 0.64f, 0.68f, 0.45f);
  std::int32_t id = 0;
  for (std::size_t l = 0; l < hand.links().size(); ++l) {
    for (const hand::CollisionShape& shape : hand.links()[l].shapes) {
      const Eigen::Isometry3d placed = palm * frames[l] * shape.origin;
      using Kind = hand::CollisionShape::Kind;
      Marker marker;
      if (shape.kind == Kind::kConvex) {
        marker = new_marker(ns, id++, kTriangleList, frame);
        marker.scale().x(1.0);
        marker.scale().y(1.0);
        marker.scale().z(1.0);
        for (Eigen::Index f = 0; f < shape.hull.faces.cols(); ++f) {
          for (int corner = 0; corner < 3; ++corner)
            marker.points().push_back(
                point(placed * shape.hull.vertices.col(shape.hull.faces(corner, f))));
        }
      } else {
        const std::int32_t type = shape.kind == Kind::kBox
                                      ? kCube
                                      : (shape.kind == Kind::kCylinder ? kCylinder : kSphere);
        marker = new_marker(ns, id++, type, frame);
        marker.pose(pose_of(placed.translation(), Eigen::Quaterniond(placed.linear())));
        Eigen::Vector3d scale = shape.size;  // a box's full sizes
        if (shape.kind == Kind::kCylinder)
          scale = {2 * shape.size(0), 2 * shape.size(0), shape.size(1)};
        if (shape.kind == Kind::kSphere) scale = Eigen::Vector3d::Constant(2 * shape.size(0));
        marker.scale().x(scale.x());
        marker.scale().y(scale.y());
        marker.scale().z(scale.z());
      }
      marker.color(grey);
      out.markers().push_back(std::move(marker));
    }
  }
}

namespace {

std::string epsilon_text(double epsilon) {
  std::ostringstream text;
  text << std::setprecision(4) << "eps " << epsilon;
  return text.str();
}

std::size_t grasps_drawn(const std::vector<GraspRecord>& grasps, VizMode mode) {
  if (mode == VizMode::kOff) return 0;
  return mode == VizMode::kBest ? std::min<std::size_t>(1, grasps.size()) : grasps.size();
}

}  // namespace

MarkerArray progress_markers(const std::string& goal, const GraspRecord& best, int generation,
                             const ContactModel& model, const VizFrame& frame) {
  MarkerArray out;
  add_grasp_markers(
      best, model, goal_namespace(goal) + "/best", 1,
      epsilon_text(best.epsilon) + "  (generation " + std::to_string(generation) + ")", frame, out);
  return out;
}

MarkerArray result_markers(const std::string& goal, const std::vector<GraspRecord>& grasps,
                           VizMode mode, const ContactModel& model, const hand::HandModel* hand,
                           const VizFrame& frame) {
  MarkerArray out;
  const std::string prefix = goal_namespace(goal);
  const std::size_t count = grasps_drawn(grasps, mode);
  if (mode != VizMode::kOff && grasps.empty()) {
    // No grasp at the end (none held, or the hand fitted none): the feedback's best goes.
    for (std::int32_t id = 0; id < 4; ++id) {
      Marker gone = new_marker(prefix + "/best", id, kSphereList, frame);
      gone.action(kDelete);
      out.markers().push_back(std::move(gone));
    }
    return out;
  }
  for (std::size_t k = 0; k < count; ++k) {
    const int rank = static_cast<int>(k) + 1;
    add_grasp_markers(
        grasps[k], model, rank == 1 ? prefix + "/best" : prefix + "/rank_" + std::to_string(rank),
        rank, "#" + std::to_string(rank) + " " + epsilon_text(grasps[k].epsilon), frame, out);
  }
  if (count > 0 && hand && grasps[0].hand && grasps[0].hand->hand == hand->name())
    add_hand_markers(*hand, *grasps[0].hand, prefix + "/hand", frame, out);
  return out;
}

PoseArray result_poses(const std::vector<GraspRecord>& grasps, VizMode mode,
                       const VizFrame& frame) {
  PoseArray poses;
  poses.header().stamp(frame.stamp);
  poses.header().frame_id(frame.frame_id);
  const std::size_t count = grasps_drawn(grasps, mode);
  for (std::size_t k = 0; k < count; ++k) {
    poses.poses().push_back(
        pose_of(grasps[k].pose.position * frame.metres_per_unit, grasps[k].pose.orientation));
  }
  return poses;
}

bool RateLimiter::admit(double now_s) {
  // A nanosecond's slack: 5.1 - 5.0 is a little under 0.1 in floating point.
  if (any_ && now_s - last_s_ < min_interval_s_ - 1e-9) return false;
  any_ = true;
  last_s_ = now_s;
  return true;
}

}  // namespace graspga::viz
