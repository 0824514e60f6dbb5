#pragma once
/// @file
/// The pose of a grasp: where a hand's frame sits for its contacts (docs/contact-model.md,
/// "Grasp pose"). Position: the contacts' centroid. Orientation: their principal axes.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace graspga {

/// A position and a unit quaternion, in the object's frame and unit.
struct GraspPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< w >= 0.
};

/// The pose of D >= 3 contacts with their unit inward normals, listed in ascending point index
/// (the order a grasp is reported in). With p the centroid and e1, e2, e3 the principal axes of
/// the contacts about p, spreads (eigenvalues) l1 <= l2 <= l3:
/// - z = e1, the normal of the contacts' best plane (the plane of 3 contacts), signed along the
///   sum s of the inward normals (the way the fingers push); if l2 - l1 <= 1e-6 l3 the plane is
///   not defined and z = s / |s|; ties of the sign go to the largest component of z positive.
/// - x = e3 made orthogonal to z, the contacts' long axis, signed towards the first contact; if
///   l3 - l2 <= 1e-6 l3 (no long axis) x points from p to the first contact, projected on the
///   plane orthogonal to z.
/// - y = z x x, so (x, y, z) is right-handed; the quaternion has w >= 0.
/// Invariant under translation and uniform scaling of the contacts.
/// @throws std::invalid_argument for fewer than 3 contacts, sizes that differ, or contacts
///         that all coincide.
GraspPose grasp_pose(const std::vector<Eigen::Vector3d>& contacts,
                     const std::vector<Eigen::Vector3d>& normals);

}  // namespace graspga
