#include "core/geometry/grasp_pose.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace graspga {
namespace {

constexpr double kSpreadTie = 1e-6;

/// v with the sign that makes its largest-magnitude component positive.
Eigen::Vector3d canonical_sign(const Eigen::Vector3d& v) {
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  return v[largest] < 0.0 ? Eigen::Vector3d(-v) : v;
}

/// Unit v projected on the plane orthogonal to unit z, or a zero vector if v is along z.
Eigen::Vector3d orthogonal_part(const Eigen::Vector3d& v, const Eigen::Vector3d& z) {
  const Eigen::Vector3d part = v - v.dot(z) * z;
  const double length = part.norm();
  return length > 1e-12 * std::max(1.0, v.norm()) ? Eigen::Vector3d(part / length)
                                                  : Eigen::Vector3d::Zero();
}

}  // namespace

GraspPose grasp_pose(const std::vector<Eigen::Vector3d>& contacts,
                     const std::vector<Eigen::Vector3d>& normals) {
  if (contacts.size() < 3 || contacts.size() != normals.size()) {
    throw std::invalid_argument("a grasp pose needs at least 3 contacts, each with a normal; got " +
                                std::to_string(contacts.size()) + " contacts and " +
                                std::to_string(normals.size()) + " normals");
  }
  GraspPose pose;
  for (const auto& c : contacts) pose.position += c;
  pose.position /= static_cast<double>(contacts.size());
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  Eigen::Vector3d push = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d d = contacts[i] - pose.position;
    spread += d * d.transpose();
    push += normals[i];
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(spread);
  const Eigen::Vector3d& l = solver.eigenvalues();  // ascending
  const Eigen::Matrix3d& e = solver.eigenvectors();
  if (!(l[2] > 0.0)) throw std::invalid_argument("a grasp pose needs contacts that differ");
  const double tie = kSpreadTie * l[2];

  Eigen::Vector3d z = e.col(0);
  if (!(l[1] - l[0] > tie) && push.norm() > 1e-12) z = push.normalized();
  const double along = z.dot(push);
  if (along < 0.0) {
    z = -z;
  } else if (along == 0.0) {
    z = canonical_sign(z);
  }

  const Eigen::Vector3d first = contacts.front() - pose.position;
  Eigen::Vector3d x = orthogonal_part(e.col(2), z);
  if (!(l[2] - l[1] > tie) || x.isZero()) {
    const Eigen::Vector3d toward_first = orthogonal_part(first, z);
    if (!toward_first.isZero()) x = toward_first;
  }
  if (x.isZero()) x = orthogonal_part(e.col(1), z);  // every contact on the z axis: impossible
  const double side = x.dot(first);
  if (side < 0.0) {
    x = -x;
  } else if (side == 0.0) {
    x = canonical_sign(x);
  }
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rotation;
  rotation << x, y, z;
  pose.orientation = Eigen::Quaterniond(rotation).normalized();
  if (pose.orientation.w() < 0.0) pose.orientation.coeffs() *= -1.0;
  return pose;
}

}  // namespace graspga
