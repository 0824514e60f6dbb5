#include "core/geometry/shapes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = 3.14159265358979323846;

// Closed and consistently wound: every directed edge once, and its reverse once.
void expect_closed_and_consistent(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    for (int k = 0; k < 3; ++k) ++directed[{mesh.faces(k, f), mesh.faces((k + 1) % 3, f)}];
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u)
        << "edge " << edge.first << "-" << edge.second << " has no twin";
  }
}

TriangleMesh flipped(TriangleMesh mesh) {
  mesh.faces.row(1).swap(mesh.faces.row(2));
  return mesh;
}

// The UV tessellation's quads are planar trapezoids, so each stack is a frustum of a regular
// 7-gon pyramid (the caps are pyramids). Volume of the unit-sphere version; an affine map
// scales it by abc.
double ellipsoid42_unit_volume() {
  constexpr int kSlices = 7;
  constexpr int kStacks = 4;
  const auto polygon_area = [](double r) {
    return 0.5 * kSlices * r * r * std::sin(2 * kPi / kSlices);
  };
  double volume = 0.0;
  for (int i = 0; i < kStacks; ++i) {
    const double top = kPi * i / kStacks;
    const double bottom = kPi * (i + 1) / kStacks;
    const double a1 = polygon_area(std::sin(top));
    const double a2 = polygon_area(std::sin(bottom));
    volume += (std::cos(top) - std::cos(bottom)) / 3.0 * (a1 + a2 + std::sqrt(a1 * a2));
  }
  return volume;
}

TEST(ShapesTest, Ellipsoid42HasExactly42FacesOnTheEllipsoid) {
  const double a = 0.06, b = 0.04, c = 0.03;
  const TriangleMesh mesh = make_ellipsoid42(a, b, c);
  EXPECT_EQ(mesh.faces.cols(), 42);
  EXPECT_EQ(mesh.vertices.cols(), 23);
  for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v) {
    const Eigen::Vector3d p = mesh.vertices.col(v);
    EXPECT_NEAR(std::pow(p.x() / a, 2) + std::pow(p.y() / b, 2) + std::pow(p.z() / c, 2), 1.0,
                1e-12);
  }
  expect_closed_and_consistent(mesh);
}

TEST(ShapesTest, Ellipsoid42VolumeIsTheTessellatedEllipsoids) {
  const double a = 0.06, b = 0.04, c = 0.03;
  const double volume = signed_volume(make_ellipsoid42(a, b, c));
  const double ellipsoid = 4.0 / 3.0 * kPi * a * b * c;
  EXPECT_GT(volume, 0.0);  // wound outward
  EXPECT_NEAR(volume, a * b * c * ellipsoid42_unit_volume(), 1e-12 * ellipsoid);
  // So coarse a tessellation keeps 74% of the ellipsoid; it is inscribed, so never more.
  EXPECT_GT(volume, 0.74 * ellipsoid);
  EXPECT_LT(volume, ellipsoid);
}

TEST(ShapesTest, DefaultEllipsoidUsesTheNamedSemiAxes) {
  const TriangleMesh mesh = make_ellipsoid42();
  EXPECT_DOUBLE_EQ(mesh.vertices.row(0).maxCoeff(), kEllipsoidSemiAxisX);
  EXPECT_DOUBLE_EQ(mesh.vertices.row(2).maxCoeff(), kEllipsoidSemiAxisZ);
  EXPECT_DOUBLE_EQ(mesh.vertices.row(2).minCoeff(), -kEllipsoidSemiAxisZ);
  EXPECT_EQ(mesh.vertices, make_ellipsoid42(0.06, 0.04, 0.03).vertices);
}

TEST(ShapesTest, TorusIsClosedWithTheTessellatedVolume) {
  const double major = 0.05, minor = 0.02;
  const int m = 48, n = 24;
  const TriangleMesh mesh = make_torus(major, minor, m, n);
  EXPECT_EQ(mesh.vertices.cols(), m * n);
  EXPECT_EQ(mesh.faces.cols(), 2 * m * n);
  expect_closed_and_consistent(mesh);
  // Each of the m wedges between meridian planes holds the tube's n-gon section, swept with
  // Jacobian rho sin(2 pi / m): volume m sin(2 pi / m) * R * area(n-gon).
  const double section = 0.5 * n * minor * minor * std::sin(2 * kPi / n);
  const double tessellated = m * std::sin(2 * kPi / m) * major * section;
  const double torus = 2 * kPi * kPi * major * minor * minor;
  const double volume = signed_volume(mesh);
  EXPECT_NEAR(volume, tessellated, 1e-12 * torus);
  EXPECT_NEAR(volume, torus, 0.015 * torus);
  EXPECT_NEAR(surface_area(mesh), 4 * kPi * kPi * major * minor,
              0.01 * 4 * kPi * kPi * major * minor);
}

TEST(ShapesTest, DefaultTorusUsesTheNamedDimensions) {
  const TriangleMesh mesh = make_torus();
  EXPECT_EQ(mesh.faces.cols(), 2 * kTorusMajorSegments * kTorusMinorSegments);
  EXPECT_DOUBLE_EQ(mesh.vertices.row(0).maxCoeff(), kTorusMajorRadius + kTorusMinorRadius);
  EXPECT_DOUBLE_EQ(mesh.vertices.row(2).maxCoeff(), kTorusMinorRadius);
}

TEST(ShapesTest, SampledEllipsoidNormalsPointInward) {
  Random rng(42);
  const SurfaceSample sample = sample_surface(make_ellipsoid42(), 5000, rng);
  EXPECT_FALSE(sample.winding_was_inward);
  for (Eigen::Index i = 0; i < sample.points.size(); ++i) {
    // Convex around the origin: inward means towards it.
    EXPECT_GT(sample.points.normals.col(i).dot(-sample.points.positions.col(i)), 0.0) << i;
  }
}

TEST(ShapesTest, SampledTorusNormalsPointToTheCoreCircle) {
  Random rng(43);
  const SurfaceSample sample = sample_surface(make_torus(), 5000, rng);
  EXPECT_FALSE(sample.winding_was_inward);
  for (Eigen::Index i = 0; i < sample.points.size(); ++i) {
    const Eigen::Vector3d p = sample.points.positions.col(i);
    const Eigen::Vector3d q =
        kTorusMajorRadius * Eigen::Vector3d(p.x(), p.y(), 0.0).normalized();  // nearest core point
    EXPECT_GT(sample.points.normals.col(i).dot(q - p), 0.0) << i;
  }
}

TEST(ShapesTest, FlippedWindingGivesTheSameInwardNormals) {
  for (const TriangleMesh& mesh : {make_ellipsoid42(), make_torus()}) {
    Random rng_outward(8);
    Random rng_inward(8);
    const SurfaceSample outward = sample_surface(mesh, 1000, rng_outward);
    const SurfaceSample inward = sample_surface(flipped(mesh), 1000, rng_inward);
    EXPECT_FALSE(outward.winding_was_inward);
    EXPECT_TRUE(inward.winding_was_inward);
    EXPECT_TRUE(outward.points.normals.isApprox(inward.points.normals, 1e-12));
  }
}

TEST(ShapesTest, RejectsBadEllipsoid) {
  EXPECT_THAT([] { make_ellipsoid42(0.0, 1.0, 1.0); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("ellipsoid42: semi-axis a must be positive and finite, got 0")));
  EXPECT_THAT([] { make_ellipsoid42(1.0, -2.0, 1.0); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("semi-axis b must be positive and finite, got -2")));
  EXPECT_THAT([] { make_ellipsoid42(1.0, 1.0, std::numeric_limits<double>::quiet_NaN()); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("semi-axis c must be positive and finite, got nan")));
}

TEST(ShapesTest, RejectsBadTorus) {
  EXPECT_THAT([] { make_torus(0.0, 0.01, 8, 8); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("torus: major radius must be positive and finite, got 0")));
  EXPECT_THAT([] { make_torus(0.05, -0.01, 8, 8); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("torus: minor radius must be positive and finite, got -0.01")));
  EXPECT_THAT([] { make_torus(0.05, std::numeric_limits<double>::infinity(), 8, 8); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("minor radius must be positive and finite, got inf")));
  EXPECT_THAT([] { make_torus(0.05, 0.05, 8, 8); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("torus: minor radius 0.05 must be smaller than major radius 0.05")));
  EXPECT_THAT([] { make_torus(0.05, 0.02, 2, 8); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("torus: needs at least 3 segments each way, got 2 x 8")));
  EXPECT_THAT([] { make_torus(0.05, 0.02, 8, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("got 8 x 0")));
  EXPECT_THAT([] { make_torus(0.05, 0.02, 100000, 1000); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("exceed 10000000 vertices")));
}

}  // namespace
}  // namespace graspga
