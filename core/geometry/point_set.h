#pragma once
/// @file
/// The object a grasp is planned on: surface points with unit inward normals.

#include <Eigen/Core>
#include <string>

namespace graspga {

/// N surface points of an object with their unit normals pointing **into** the object.
/// Column i of `positions` and of `normals` belong to point i; both are 3 x N and column-major,
/// so their memory is the flat `x0 y0 z0 x1 y1 z1 ...` layout of the wire and file formats.
struct PointSet {
  Eigen::Matrix3Xd positions;  ///< 3 x N point coordinates.
  Eigen::Matrix3Xd normals;    ///< 3 x N unit inward normals.

  /// Number of points N.
  Eigen::Index size() const { return positions.cols(); }
};

/// Smallest point set a 4-finger grasp can be planned on.
inline constexpr Eigen::Index kMinimumPoints = 4;

/// Checks positions alone: at least kMinimumPoints points, all coordinates finite.
/// @param what  name of the input used in messages, e.g. "object 'duck'".
/// @throws std::invalid_argument naming the problem and the first offending point.
void validate_positions(const Eigen::Matrix3Xd& positions, const std::string& what = "point set");

/// Checks that no point is given twice (the same three coordinates): two fingers on one point
/// would be one contact. O(N log N). Inputs (files, goals) are checked with it; the core takes
/// coincident points, as degenerate geometry.
/// @throws std::invalid_argument "point J duplicates point I at (x, y, z); remove duplicate
///         points" (I < J, the first duplicate in coordinate order).
void validate_distinct_positions(const Eigen::Matrix3Xd& positions,
                                 const std::string& what = "point set");

/// Checks a whole point set: validate_positions(), validate_distinct_positions(), then as many
/// normals as positions, every normal finite and of unit length (within 1e-6; a zero normal is
/// named as such).
/// @throws std::invalid_argument naming the problem and the first offending point.
void validate_point_set(const PointSet& points, const std::string& what = "point set");

/// Returns `normals` with every column scaled to unit length; columns already of unit length
/// (within 1e-12) are returned bit for bit unchanged.
/// @throws std::invalid_argument if a normal is zero (below 1e-12) or not finite.
Eigen::Matrix3Xd normalized_normals(Eigen::Matrix3Xd normals,
                                    const std::string& what = "point set");

/// @throws std::invalid_argument "fit_size: set with scale 2; give one of them" when both size
///         an object (fit_size > 0 and scale not 1).
void check_size_options(double scale, double fit_size);

/// The factor that makes an object the size asked for: `fit_size` over the diagonal of the
/// positions' bounding box when fit_size > 0, else `scale`.
/// @throws std::invalid_argument as check_size_options(), or when fit_size > 0 and every
///         position coincides.
double size_factor(const Eigen::Matrix3Xd& positions, double scale, double fit_size);

}  // namespace graspga
