// Forward kinematics and fingertip Jacobians over KDL's recursive solvers.
#include "hand/fitting/hand_kinematics.h"

#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

namespace graspga::hand {
namespace {

/// The finger's joint angles of the hand's `joints`, into `q` (sized once: no allocation).
const KDL::JntArray& finger_joints(const Finger& finger, const Eigen::VectorXd& joints,
                                   KDL::JntArray& q) {
  for (std::size_t j = 0; j < finger.joints.size(); ++j) {
    q(static_cast<unsigned>(j)) = joints[finger.joints[j]];
  }
  return q;
}

}  // namespace

Eigen::Isometry3d to_isometry(const KDL::Frame& frame) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) result.linear()(r, c) = frame.M(r, c);
    result.translation()[r] = frame.p(r);
  }
  return result;
}

HandKinematics::HandKinematics(const HandModel& model) : model_(model) {
  for (const Finger& finger : model.fingers()) {
    position_solvers_.push_back(std::make_unique<KDL::ChainFkSolverPos_recursive>(finger.chain));
    jacobian_solvers_.push_back(std::make_unique<KDL::ChainJntToJacSolver>(finger.chain));
    segment_frames_.emplace_back(finger.chain.getNrOfSegments());
    finger_angles_.emplace_back(finger.chain.getNrOfJoints());
    finger_jacobians_.emplace_back(finger.chain.getNrOfJoints());
  }
}

Eigen::Vector3d HandKinematics::tip_in_palm(int finger, const Eigen::VectorXd& joints,
                                            Eigen::Matrix3Xd* jacobian) {
  const auto index = static_cast<std::size_t>(finger);
  const KDL::JntArray& q = finger_joints(model_.fingers()[index], joints, finger_angles_[index]);
  KDL::Frame tip;
  position_solvers_[index]->JntToCart(q, tip);
  if (jacobian) {
    KDL::Jacobian& full = finger_jacobians_[index];
    jacobian_solvers_[index]->JntToJac(q, full);
    jacobian->resize(3, static_cast<Eigen::Index>(q.rows()));
    for (unsigned c = 0; c < q.rows(); ++c) {
      for (int r = 0; r < 3; ++r) (*jacobian)(r, c) = full(static_cast<unsigned>(r), c);
    }
  }
  return Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z());
}

void HandKinematics::segment_jacobian(int finger, const Eigen::VectorXd& joints, int segment,
                                      Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) {
  const auto index = static_cast<std::size_t>(finger);
  const KDL::JntArray& q = finger_joints(model_.fingers()[index], joints, finger_angles_[index]);
  KDL::Jacobian& full = finger_jacobians_[index];
  jacobian_solvers_[index]->JntToJac(q, full, segment + 1);
  jacobian.resize(6, static_cast<Eigen::Index>(q.rows()));
  for (unsigned c = 0; c < q.rows(); ++c) {
    for (int r = 0; r < 6; ++r) jacobian(r, c) = full(static_cast<unsigned>(r), c);
  }
}

void HandKinematics::link_frames(const Eigen::VectorXd& joints,
                                 std::vector<Eigen::Isometry3d>& frames) {
  for (std::size_t f = 0; f < model_.fingers().size(); ++f) {
    position_solvers_[f]->JntToCart(finger_joints(model_.fingers()[f], joints, finger_angles_[f]),
                                    segment_frames_[f]);
  }
  frames.resize(model_.links().size());
  for (std::size_t i = 0; i < model_.links().size(); ++i) {
    const HandLink& link = model_.links()[i];
    frames[i] = link.finger < 0
                    ? Eigen::Isometry3d::Identity()
                    : to_isometry(segment_frames_[static_cast<std::size_t>(link.finger)]
                                                 [static_cast<std::size_t>(link.segment)]);
  }
}

}  // namespace graspga::hand
