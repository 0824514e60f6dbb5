#pragma once
/// @file
/// A robot hand's configuration at a grasp (docs/hands.md): where its palm is and what each joint
/// is, as a run record reports it. The hand library (hand/fitting) finds it; this is the data.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geometry/grasp_pose.h"

namespace graspga {

/// A hand at a grasp, in the object's frame and length unit (angles in radians).
struct HandConfiguration {
  std::string hand;                          ///< The hand's name, "allegro4".
  GraspPose palm;                            ///< The palm link's frame.
  std::vector<std::string> joint_names;      ///< Every moving joint, in the hand's order.
  std::vector<double> joint_positions;       ///< At the grasp, within the joints' limits.
  std::vector<double> pre_grasp_positions;   ///< The hand opened before closing on the object.
  std::vector<std::string> fingers;          ///< The finger at each contact, in contact order.
  std::vector<Eigen::Vector3d> tip_centres;  ///< Each fingertip sphere's centre, contact order.
  std::vector<double> tip_distances;         ///< |tip centre - target| per contact.
  double clearance = 0.0;  ///< Least signed distance of the hand's links to the object's points
                           ///< (below 0: a point that far inside a link).
};

}  // namespace graspga
