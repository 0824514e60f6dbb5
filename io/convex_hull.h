#pragma once
/// @file
/// The convex hull of points (CGAL's convex_hull_3), as a hand's mesh collision geometry is
/// taken (docs/hands.md, "The description").

#include <Eigen/Core>
#include <string>

#include "hand/model/hand_model.h"

namespace graspga {

/// The convex hull of the columns of `points`, its triangles wound outward.
/// @throws std::invalid_argument "WHAT: its points are flat (no convex hull of volume)" for
///         fewer than 4 points or points on one plane.
hand::ConvexHull convex_hull(const Eigen::Matrix3Xd& points, const std::string& what);

}  // namespace graspga
