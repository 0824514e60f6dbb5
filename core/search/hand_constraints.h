#pragma once
/// @file
/// What a hand and its scene allow (docs/search.md, "Hand and scene constraints"): how far apart
/// contacts may be, regions no finger may touch, and the directions fingers may push from.
/// Points a constraint excludes are never genes; a grasp that breaks a pairwise limit has
/// fitness 0 (planner.h applies both to every search).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/point_set.h"
#include "core/quality/grasp.h"

namespace graspga {

/// Excludes the points p with normal . p > offset (a table under the object at height z0 is
/// normal (0, 0, -1), offset -z0).
struct ExcludedHalfspace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< Not zero; need not be unit.
  double offset = 0.0;
};

/// Excludes the points inside the closed axis-aligned box [min, max].
struct ExcludedBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  ///< min <= max componentwise.
};

/// Allows only the points whose inward normal is within max_angle_deg of `direction`.
struct ApproachCone {
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  ///< Not zero; need not be unit.
  double max_angle_deg = 90.0;                            ///< In (0, 180].
};

/// Hand and scene constraints of one request, in the object's length unit. Default: none.
struct HandConstraints {
  double max_span = 0.0;        ///< Largest distance between two contacts; 0: no limit.
  double min_separation = 0.0;  ///< Smallest distance between two contacts; 0: no limit.
  std::vector<ExcludedHalfspace> excluded_halfspaces;
  std::vector<ExcludedBox> excluded_boxes;
  std::optional<ApproachCone> approach;

  /// A limit on pairs of contacts (span or separation) is set.
  bool limits_pairs() const { return max_span > 0.0 || min_separation > 0.0; }
  /// A limit on single points (a region or an approach cone) is set.
  bool limits_points() const {
    return !excluded_halfspaces.empty() || !excluded_boxes.empty() || approach.has_value();
  }
};

/// @throws std::invalid_argument naming the constraint: a negative or non-finite span or
///         separation, a separation above the span, a zero or non-finite normal or direction, a
///         box with min > max, or an approach angle outside (0, 180].
void validate_hand_constraints(const HandConstraints& constraints);

/// Whether a point (position p, inward normal n) may be touched: outside every excluded region
/// and, with an approach cone, its normal within the cone.
bool point_allowed(const HandConstraints& constraints, const Eigen::Vector3d& position,
                   const Eigen::Vector3d& normal);

/// The indices (ascending) of the points that may be touched.
std::vector<std::int32_t> allowed_points(const HandConstraints& constraints,
                                         const PointSet& points);

/// Whether the grasp's contacts keep the pairwise limits: every pair at most max_span apart and
/// at least min_separation apart (distances between positions, compared squared).
bool pairs_allowed(const HandConstraints& constraints, const Eigen::Matrix3Xd& positions,
                   const Grasp& grasp);

/// What the grasp breaks, e.g. "contacts 12 and 40 are 0.12 apart, above max_span 0.1" or
/// "point 7 is in excluded box 0"; empty if it keeps every constraint.
std::string constraint_violation(const HandConstraints& constraints, const PointSet& points,
                                 const Grasp& grasp);

}  // namespace graspga
