#pragma once
/// @file
/// Analytic test objects as triangle meshes, wound outward.

#include "core/geometry/triangle_mesh.h"

namespace graspga {

/// Semi-axes of the built-in "ellipsoid42" object along x, y and z, in metres: a hand-sized
/// egg of 12 x 8 x 6 cm, with three different axes so that no grasp is symmetric by accident.
inline constexpr double kEllipsoidSemiAxisX = 0.06;
inline constexpr double kEllipsoidSemiAxisY = 0.04;
inline constexpr double kEllipsoidSemiAxisZ = 0.03;

/// Radius of the core circle of the built-in "torus" object (in the xy plane, about z), metres.
inline constexpr double kTorusMajorRadius = 0.05;
/// Radius of the tube of the built-in "torus" object, metres: a 14 cm ring, 4 cm thick.
inline constexpr double kTorusMinorRadius = 0.02;
/// Segments around the core circle of the built-in torus.
inline constexpr int kTorusMajorSegments = 48;
/// Segments around the tube of the built-in torus.
inline constexpr int kTorusMinorSegments = 24;

/// A coarse ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 with exactly 42 triangles: a UV
/// tessellation with 7 slices around z and 4 stacks from pole to pole (23 vertices, all on the
/// ellipsoid). Its flat faces give a few distinct normal directions, as a faceted object does.
/// @param a, b, c  semi-axes along x, y, z (metres), each positive and finite.
/// @return a mesh with 3 x 23 vertices and 3 x 42 faces, wound outward.
/// @throws std::invalid_argument naming the first semi-axis that is not positive and finite.
TriangleMesh make_ellipsoid42(double a = kEllipsoidSemiAxisX, double b = kEllipsoidSemiAxisY,
                              double c = kEllipsoidSemiAxisZ);

/// A torus around the z axis: core circle of radius `major_radius` in the xy plane, tube of
/// radius `minor_radius`. Vertices lie on the torus; the mesh is closed and wound outward.
/// @param major_segments  segments around the core circle, at least 3.
/// @param minor_segments  segments around the tube, at least 3.
/// @return a mesh with 3 x (major * minor) vertices and 3 x (2 * major * minor) faces.
/// @throws std::invalid_argument for a radius that is not positive and finite, for
///         minor_radius >= major_radius (a self-intersecting horn or spindle torus), or for
///         fewer than 3 segments or more than 10^7 vertices.
TriangleMesh make_torus(double major_radius = kTorusMajorRadius,
                        double minor_radius = kTorusMinorRadius,
                        int major_segments = kTorusMajorSegments,
                        int minor_segments = kTorusMinorSegments);

}  // namespace graspga
