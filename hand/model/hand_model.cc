// A hand model from URDF text and a hand description: KDL chains from the palm to each tip, the
// joints' limits and the links' collision primitives.
#include "hand/model/hand_model.h"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <mutex>
#include <set>

namespace graspga::hand {
namespace {

KDL::Frame to_kdl(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

Eigen::Isometry3d to_eigen(const urdf::Pose& pose) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  frame.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return frame;
}

std::string quoted(const std::string& name) { return "'" + name + "'"; }

/// Keeps what urdfdom logs through console_bridge while it parses, instead of printing it.
class KeptErrors final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_.empty()) first_ = text;
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

/// Parses URDF text; on failure, the first error urdfdom gave is in `error`.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& text, std::string& error) {
  static std::mutex mutex;  // console_bridge's handler is one for the process
  const std::lock_guard<std::mutex> lock(mutex);
  KeptErrors kept;
  console_bridge::useOutputHandler(&kept);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  error = kept.first();
  return model;
}

/// The KDL segment of the URDF joint that ends at `joint->child_link_name`, as kdl_parser makes
/// it: the joint turns (or slides) about its axis, given in the parent frame, through the origin.
KDL::Segment segment_of(const urdf::Joint& joint) {
  const KDL::Frame origin = to_kdl(joint.parent_to_joint_origin_transform);
  const KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::RotAxis),
                          origin);
    case urdf::Joint::PRISMATIC:
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::TransAxis),
                          origin);
    case urdf::Joint::FIXED:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, KDL::Joint::Fixed), origin);
    default:
      throw HandModelError("joint " + quoted(joint.name) +
                           " is neither revolute, prismatic nor fixed; a hand's joints must be");
  }
}

/// A hull's face planes: unit outward normals and offsets. @throws HandModelError if flat.
void add_planes(CollisionShape& shape, const std::string& link) {
  const ConvexHull& hull = shape.hull;
  shape.plane_normals.resize(3, hull.faces.cols());
  shape.plane_offsets.resize(hull.faces.cols());
  for (Eigen::Index f = 0; f < hull.faces.cols(); ++f) {
    const Eigen::Vector3d a = hull.vertices.col(hull.faces(0, f));
    const Eigen::Vector3d normal =
        (hull.vertices.col(hull.faces(1, f)) - a).cross(hull.vertices.col(hull.faces(2, f)) - a);
    if (!(normal.norm() > 0.0)) {
      throw HandModelError("link '" + link + "' has a mesh whose convex hull is flat");
    }
    shape.plane_normals.col(f) = normal.normalized();
    shape.plane_offsets[f] = shape.plane_normals.col(f).dot(a);
  }
}

std::vector<CollisionShape> shapes_of(const urdf::Link& link, const MeshHullLoader& meshes) {
  std::vector<CollisionShape> shapes;
  for (const auto& collision : link.collision_array) {
    if (!collision || !collision->geometry) continue;
    CollisionShape shape;
    shape.origin = to_eigen(collision->origin);
    const urdf::Geometry& geometry = *collision->geometry;
    switch (geometry.type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(geometry);
        shape.kind = CollisionShape::Kind::kBox;
        shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
        shape.kind = CollisionShape::Kind::kCylinder;
        shape.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0.0);
        break;
      }
      case urdf::Geometry::SPHERE:
        shape.kind = CollisionShape::Kind::kSphere;
        shape.size = Eigen::Vector3d(static_cast<const urdf::Sphere&>(geometry).radius, 0, 0);
        break;
      case urdf::Geometry::MESH: {
        if (!meshes) {
          throw HandModelError("link " + quoted(link.name) +
                               " has mesh collision geometry, and no mesh files can be read here "
                               "(a bundled hand's URDF, or a hand sent to a server)");
        }
        const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
        shape.kind = CollisionShape::Kind::kConvex;
        shape.hull =
            meshes(mesh.filename, Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z));
        add_planes(shape, link.name);
        shapes.push_back(shape);
        continue;
      }
      default:
        throw HandModelError("link " + quoted(link.name) +
                             " has collision geometry of a kind "
                             "graspga does not know");
    }
    if (!(shape.size.minCoeff() >= 0.0) ||
        (shape.kind == CollisionShape::Kind::kBox && !(shape.size.minCoeff() > 0.0)) ||
        !(shape.size.x() > 0.0)) {
      throw HandModelError("link " + quoted(link.name) + " has a collision shape of no size");
    }
    shapes.push_back(shape);
  }
  return shapes;
}

}  // namespace

HandModel::HandModel(const std::string& urdf_text, HandDescription description,
                     const MeshHullLoader& meshes)
    : description_(std::move(description)), urdf_text_(urdf_text) {
  std::string error;
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(urdf_text, error);
  if (!urdf) {
    throw HandModelError("the URDF of hand " + quoted(description_.name) + " is invalid" +
                         (error.empty() ? "" : ": " + error));
  }
  const urdf::LinkConstSharedPtr palm = urdf->getLink(description_.palm);
  if (!palm) throw HandModelError("the URDF has no palm link " + quoted(description_.palm));

  // Each finger's chain: the joints from its tip up to the palm, then top-down.
  std::map<std::string, std::pair<int, int>> on_chain;  // link -> (finger, segment)
  std::set<std::string> chain_joints;
  for (std::size_t f = 0; f < description_.fingers.size(); ++f) {
    const FingerDescription& finger_description = description_.fingers[f];
    urdf::LinkConstSharedPtr link = urdf->getLink(finger_description.tip);
    if (!link) {
      throw HandModelError("the URDF has no tip link " + quoted(finger_description.tip) +
                           " of finger " + quoted(finger_description.name));
    }
    std::vector<urdf::JointConstSharedPtr> path;
    while (link->name != palm->name) {
      if (!link->parent_joint) {
        throw HandModelError("tip link " + quoted(finger_description.tip) +
                             " is not below the palm link " + quoted(palm->name));
      }
      path.push_back(link->parent_joint);
      link = link->getParent();
    }
    Finger finger;
    finger.description = finger_description;
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const urdf::Joint& joint = **it;
      if (!chain_joints.insert(joint.name).second) {
        throw HandModelError("joint " + quoted(joint.name) +
                             " is on the chains of two fingers; fingers must part at the palm");
      }
      finger.chain.addSegment(segment_of(joint));
      if (joint.type != urdf::Joint::FIXED) {
        if (!joint.limits || !(joint.limits->lower <= joint.limits->upper)) {
          throw HandModelError("joint " + quoted(joint.name) + " has no limits (lower <= upper)");
        }
        finger.joints.push_back(static_cast<int>(joints_.size()));
        joints_.push_back(
            {joint.name, joint.limits->lower, joint.limits->upper, static_cast<int>(f)});
      }
      on_chain[joint.child_link_name] = {static_cast<int>(f),
                                         static_cast<int>(finger.chain.getNrOfSegments()) - 1};
    }
    if (finger_description.thumb) thumb_ = static_cast<int>(f);
    fingers_.push_back(std::move(finger));
  }

  // Every link below the palm: on a chain, or rigid with the palm or a chain's link.
  struct Pending {
    urdf::LinkConstSharedPtr link;
    int finger, segment;
    Eigen::Isometry3d offset;
  };
  std::vector<Pending> stack{{palm, -1, -1, Eigen::Isometry3d::Identity()}};
  while (!stack.empty()) {
    Pending item = stack.back();
    stack.pop_back();
    HandLink link;
    link.name = item.link->name;
    link.finger = item.finger;
    link.segment = item.segment;
    link.shapes = shapes_of(*item.link, meshes);
    for (CollisionShape& shape : link.shapes) shape.origin = item.offset * shape.origin;
    links_.push_back(std::move(link));
    for (const auto& child : item.link->child_links) {
      const auto found = on_chain.find(child->name);
      if (found != on_chain.end()) {
        stack.push_back(
            {child, found->second.first, found->second.second, Eigen::Isometry3d::Identity()});
      } else if (child->parent_joint->type == urdf::Joint::FIXED) {
        stack.push_back(
            {child, item.finger, item.segment,
             item.offset * to_eigen(child->parent_joint->parent_to_joint_origin_transform)});
      } else {
        throw HandModelError("joint " + quoted(child->parent_joint->name) + " moves link " +
                             quoted(child->name) + ", which leads to no fingertip");
      }
    }
  }

  open_pose_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joints_.size()));
  for (const auto& [name, value] : description_.open_pose) {
    bool known = false;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      if (joints_[j].name == name) {
        open_pose_[static_cast<Eigen::Index>(j)] = value;
        known = true;
      }
    }
    if (!known) throw HandModelError("open_pose names joint " + quoted(name) + ", not a finger's");
  }
  open_pose_ = clamp(open_pose_);
}

Eigen::VectorXd HandModel::middle_pose() const {
  Eigen::VectorXd pose(static_cast<Eigen::Index>(joints_.size()));
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    pose[static_cast<Eigen::Index>(j)] = 0.5 * (joints_[j].lower + joints_[j].upper);
  }
  return pose;
}

Eigen::VectorXd HandModel::clamp(const Eigen::VectorXd& joints) const {
  Eigen::VectorXd clamped = joints;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    clamped[i] = std::min(std::max(clamped[i], joints_[j].lower), joints_[j].upper);
  }
  return clamped;
}

}  // namespace graspga::hand
