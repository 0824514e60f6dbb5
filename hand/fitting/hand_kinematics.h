#pragma once
/// @file
/// Forward kinematics of a hand model with Orocos KDL: fingertip sphere centres in the palm
/// frame with their Jacobians, and every link's frame. Holds KDL solvers: one per thread.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <memory>
#include <vector>

#include "hand/model/hand_model.h"

namespace graspga::hand {

/// Kinematics of one model, which must outlive it.
class HandKinematics {
 public:
  explicit HandKinematics(const HandModel& model);

  /// Finger f's tip (its tip link's origin, the contact sphere's centre) in the palm frame at
  /// the hand's joint angles `joints`; with `jacobian`, its 3 x (finger's joints) derivative.
  Eigen::Vector3d tip_in_palm(int finger, const Eigen::VectorXd& joints,
                              Eigen::Matrix3Xd* jacobian = nullptr);

  /// The 6 x (finger's joints) Jacobian of finger f's segment `segment` tip frame (rows: linear
  /// velocity of the tip frame's origin, then angular velocity), in the palm frame.
  void segment_jacobian(int finger, const Eigen::VectorXd& joints, int segment,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian);

  /// Each link's reference frame in the palm frame (HandLink: the palm's or its segment's), in
  /// the order of model.links(); a link's shapes are placed by frames[i] * shape.origin.
  void link_frames(const Eigen::VectorXd& joints, std::vector<Eigen::Isometry3d>& frames);

  const HandModel& model() const { return model_; }

 private:
  const HandModel& model_;
  std::vector<std::unique_ptr<KDL::ChainFkSolverPos_recursive>> position_solvers_;
  std::vector<std::unique_ptr<KDL::ChainJntToJacSolver>> jacobian_solvers_;
  std::vector<std::vector<KDL::Frame>> segment_frames_;
  std::vector<KDL::JntArray> finger_angles_;     ///< Scratch, one a finger: no allocation a call.
  std::vector<KDL::Jacobian> finger_jacobians_;  ///< Likewise.
};

/// A KDL frame as an Eigen isometry.
Eigen::Isometry3d to_isometry(const KDL::Frame& frame);

}  // namespace graspga::hand
