#pragma once
/// @file
/// Fitting a hand to a grasp's contacts (docs/hands.md, "Fitting"): assign fingers to contacts,
/// then solve the palm pose and joint angles that put each fingertip sphere on its contact from
/// outside, by a bounded Levenberg-Marquardt, and accept the fit by the accept rule.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/request/hand_configuration.h"
#include "core/search/hand_constraints.h"
#include "hand/fitting/hand_collision.h"
#include "hand/fitting/hand_kinematics.h"
#include "hand/model/hand_model.h"

namespace graspga::hand {

/// How a fit is searched for and accepted. Tolerances in metres, whatever the object's unit.
struct FitSettings {
  double metres_per_unit = 1.0;  ///< The object's length unit (0.001 for mm).
  double tip_tolerance = 1e-3;   ///< Most distance of a fingertip from its target.
  double penetration_tolerance =
      1e-3;                       ///< Deepest object point inside a link, or link in a region.
  int max_iterations = 200;       ///< Levenberg-Marquardt iterations per start.
  int separation_iterations = 8;  ///< Iterations that push a hand out of the object.
  int separations = 4;            ///< Starts per fit that may be pushed out of the object.
  int palm_rotations = 3;         ///< Starts per assignment: turns about the opposition axis.
  HandConstraints scene;          ///< Its excluded half-spaces and boxes, in the object's unit.
};

/// What one fit tried.
struct FitOutcome {
  int assignments = 0;    ///< Finger assignments tried.
  int solves = 0;         ///< Starts solved.
  int iterations = 0;     ///< Levenberg-Marquardt iterations of every solve and separation.
  std::string rejection;  ///< Why the closest attempt failed ("index_tip is 3.2 mm from ..."),
                          ///< empty when it fitted.
};

/// A palm pose and joint angles, in metres (the solver's own units).
struct HandState {
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  Eigen::VectorXd joints;
};

/// Fits one hand to contacts on one object.
class HandFitter {
 public:
  /// @param object_points  the object's points in its unit (for clearance; may be empty).
  HandFitter(const HandModel& model, const Eigen::Matrix3Xd& object_points, FitSettings settings);

  /// The first fit that passes the accept rule, trying assignments in the order of their rigid
  /// alignment's residual and, for each, `palm_rotations` starts; nullopt if none passes.
  /// contacts and inward normals in the object's frame and unit, one per finger.
  std::optional<HandConfiguration> fit(const std::vector<Eigen::Vector3d>& contacts,
                                       const std::vector<Eigen::Vector3d>& normals,
                                       FitOutcome* outcome = nullptr);

  /// Least squares from `start`: tip of finger f onto targets[f] (metres), joints kept in their
  /// limits. @return the state reached; `largest_error` its largest tip distance.
  HandState solve(const std::vector<Eigen::Vector3d>& targets, HandState start,
                  double* largest_error = nullptr);

  /// Least squares from `state` with the object's points inside links as residuals too: moves
  /// the hand out of the object while its tips stay on their targets (metres).
  HandState separate(const std::vector<Eigen::Vector3d>& targets, HandState state);

  /// The fingertip centres (metres, object frame) of a state, in finger order.
  std::vector<Eigen::Vector3d> tips(const HandState& state);

 private:
  double cost(const std::vector<Eigen::Vector3d>& targets, const HandState& state);
  /// cost() plus the squared depth of every object point inside a link.
  double separation_cost(const std::vector<Eigen::Vector3d>& targets, const HandState& state);
  /// The fingertip rows of the residual and (zeroed) Jacobian: the first 3 x fingers rows, each
  /// tip's error and its derivative in the palm shift, turn and joints. @return the worst error.
  double tip_rows(const std::vector<Eigen::Vector3d>& targets, const HandState& state,
                  Eigen::VectorXd& residual, Eigen::MatrixXd& jacobian);
  /// Zeroes the columns of joints at a limit that the step would push past it.
  void hold_limits(const HandState& state, const Eigen::VectorXd& residual,
                   Eigen::MatrixXd& jacobian) const;
  /// One damped step of the rows in `jacobian` and `residual`: the state it leads to if it
  /// lowers `objective` below `current` (which it then updates), else nullopt.
  template <typename Objective>
  std::optional<HandState> damped_step(const HandState& state, const Eigen::MatrixXd& jacobian,
                                       const Eigen::VectorXd& residual, double& damping,
                                       double& current, const Objective& objective);
  /// Why the state breaks the accept rule (empty: it passes).
  std::string violation(const std::vector<Eigen::Vector3d>& targets, const HandState& state,
                        double* clearance);

  const HandModel& model_;
  HandKinematics kinematics_;
  HandCollision collision_;
  ChunkedPoints points_m_;
  FitSettings settings_;
  std::vector<Eigen::Vector3d> canonical_tips_;  ///< At the middle pose, palm frame.
  std::vector<Eigen::Isometry3d> frames_;
  std::vector<HandCollision::Penetration> penetrations_;
  int iterations_ = 0;                ///< Of the fit under way.
  Eigen::Matrix3Xd finger_jacobian_;  ///< Scratch of tip_rows().
};

/// The rigid motion T minimising sum |T a_i - b_i|^2 (Kabsch; no reflection).
Eigen::Isometry3d rigid_alignment(const std::vector<Eigen::Vector3d>& from,
                                  const std::vector<Eigen::Vector3d>& to);

}  // namespace graspga::hand
