#pragma once
// Analytic point sets for core tests: exact inward normals without any file or mesh code.

#include <Eigen/Core>
#include <cmath>

#include "core/common/random.h"
#include "core/geometry/point_set.h"

namespace graspga::testing {

/// n points uniform on the ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (by direction), with exact
/// unit inward normals -(x/a^2, y/b^2, z/c^2) normalized.
inline PointSet ellipsoid_points(Eigen::Index n, double a, double b, double c, std::uint64_t seed) {
  Random rng(seed);
  PointSet set;
  set.positions.resize(3, n);
  set.normals.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z = 2.0 * rng.uniform01() - 1.0;
    const double phi = 2.0 * M_PI * rng.uniform01();
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d p(a * r * std::cos(phi), b * r * std::sin(phi), c * z);
    set.positions.col(i) = p;
    set.normals.col(i) =
        -Eigen::Vector3d(p.x() / (a * a), p.y() / (b * b), p.z() / (c * c)).normalized();
  }
  return set;
}

/// n points on the unit sphere with inward normals.
inline PointSet sphere_points(Eigen::Index n, std::uint64_t seed) {
  return ellipsoid_points(n, 1.0, 1.0, 1.0, seed);
}

}  // namespace graspga::testing
