#pragma once
/// @file
/// A robot hand as data (docs/hands.md): its URDF's kinematic tree from the palm to each
/// fingertip as Orocos KDL chains, its joints' limits, its links' collision geometry, and what
/// the URDF cannot say (a hand description: which link is each fingertip, the fingertip's contact
/// sphere radius, which finger is the thumb, the pre-grasp opening). Parsing only: no file is read
/// here (io/hand_file.h reads a description and its URDF from disk).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <kdl/chain.hpp>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspga::hand {

/// One finger of a hand description.
struct FingerDescription {
  std::string name;     ///< "index"; unique in the hand.
  std::string tip;      ///< The fingertip link; its origin is the contact sphere's centre.
  double radius = 0.0;  ///< The contact sphere's radius, in metres (> 0).
  bool thumb = false;   ///< The finger that opposes the others (exactly one per hand).
};

/// What a hand's URDF does not say (docs/hands.md, "The description").
struct HandDescription {
  std::string name;  ///< "allegro4": the name requests use.
  std::string urdf;  ///< The URDF file, relative to the description's folder.
  std::string palm;  ///< The link whose frame is the palm pose; an ancestor of every tip.
  std::vector<FingerDescription> fingers;  ///< 2 to 5, one of them the thumb.
  double pre_grasp_opening = 0.5;  ///< In [0, 1]: pre-grasp = grasp + opening (open - grasp).
  std::map<std::string, double> open_pose;  ///< Joints not named: 0, clamped into their limits.
};

/// A description or URDF the model cannot use; what() names the file's problem.
class HandModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses a hand description's YAML text (hand/data/allegro4.yaml shows every key).
/// @throws HandModelError naming the key: a missing or unknown key, a radius <= 0, no thumb or
///         two, fewer than 2 or more than 5 fingers, an opening outside [0, 1].
HandDescription parse_hand_description(const std::string& yaml_text);

/// A convex polytope: a mesh's convex hull, its triangles wound outward.
struct ConvexHull {
  Eigen::Matrix3Xd vertices;  ///< 3 x V.
  Eigen::Matrix3Xi faces;     ///< 3 x F vertex indices, counter-clockwise seen from outside.
};

/// Reads a URDF mesh (its `filename` as the URDF gives it, scaled by `scale`) as its convex
/// hull; io/hand_file.h gives one that reads files beside the URDF.
/// @throws HandModelError naming the file.
using MeshHullLoader =
    std::function<ConvexHull(const std::string& filename, const Eigen::Vector3d& scale)>;

/// A collision primitive of a link, in the link's frame.
struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere, kConvex };
  Kind kind = Kind::kSphere;
  /// Box: the full sizes along x, y, z. Cylinder: radius, length (along z). Sphere: radius.
  /// Convex: unused.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< Shape frame in the link frame.
  ConvexHull hull;                 ///< Convex: the mesh's hull, in the shape frame.
  Eigen::Matrix3Xd plane_normals;  ///< Convex: each face's unit outward normal n ...
  Eigen::VectorXd plane_offsets;   ///< ... and offset d: the face's plane is n . p = d.
};

/// A link of the hand below the palm, with its collision geometry.
struct HandLink {
  std::string name;
  int finger = -1;   ///< The finger whose chain holds it; -1: rigid with the palm.
  int segment = -1;  ///< With a finger: the chain segment its frame is rigid with.
  /// Origins in the reference frame (the palm's, or the segment's tip frame), so that a link
  /// rigid with another through fixed joints carries those joints' offsets in its shapes.
  std::vector<CollisionShape> shapes;
};

/// A moving joint of the hand, in the order of the hand's joint vector.
struct HandJoint {
  std::string name;
  double lower = 0.0, upper = 0.0;  ///< Radians; lower <= upper.
  int finger = 0;
};

/// A finger: its KDL chain from the palm frame to its tip link's frame.
struct Finger {
  FingerDescription description;
  KDL::Chain chain;
  std::vector<int> joints;  ///< Indices in HandModel::joints(), in chain order.
};

/// A hand: fingers as chains, joints with limits, links with collision geometry.
class HandModel {
 public:
  /// @param urdf_text  the URDF's XML (only its kinematic and collision elements are used).
  /// @param meshes  reads mesh collision geometry as its convex hull; without it a mesh is an
  ///                error.
  /// @throws HandModelError naming the link or joint: a URDF urdfdom cannot parse, a palm or tip
  ///         link it lacks, a tip below no palm, a joint neither revolute, prismatic nor fixed, a
  ///         revolute joint without limits, a mesh without `meshes` or whose hull is flat.
  HandModel(const std::string& urdf_text, HandDescription description,
            const MeshHullLoader& meshes = {});

  const std::string& name() const { return description_.name; }
  const HandDescription& description() const { return description_; }
  const std::vector<Finger>& fingers() const { return fingers_; }
  const std::vector<HandJoint>& joints() const { return joints_; }
  const std::vector<HandLink>& links() const { return links_; }
  int thumb() const { return thumb_; }
  /// The open pose of the description, clamped into the limits, one value a joint.
  const Eigen::VectorXd& open_pose() const { return open_pose_; }
  /// Each joint in the middle of its limits.
  Eigen::VectorXd middle_pose() const;
  /// The joint angles clamped into their limits.
  Eigen::VectorXd clamp(const Eigen::VectorXd& joints) const;
  /// The URDF text the model was made from (the viewer draws the hand from it).
  const std::string& urdf_text() const { return urdf_text_; }

 private:
  HandDescription description_;
  std::string urdf_text_;
  std::vector<Finger> fingers_;
  std::vector<HandJoint> joints_;
  std::vector<HandLink> links_;
  Eigen::VectorXd open_pose_;
  int thumb_ = 0;
};

}  // namespace graspga::hand
