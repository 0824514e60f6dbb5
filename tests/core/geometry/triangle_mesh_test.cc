#include "core/geometry/triangle_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The cube [0, 1]^3, 12 triangles wound outward.
TriangleMesh unit_cube() {
  TriangleMesh mesh;
  mesh.vertices.resize(3, 8);
  for (int v = 0; v < 8; ++v) mesh.vertices.col(v) << (v & 1), (v >> 1) & 1, (v >> 2) & 1;
  mesh.faces.resize(3, 12);
  mesh.faces << 0, 0, 4, 4, 0, 0, 2, 2, 0, 0, 1, 1,  //
      2, 3, 5, 7, 1, 5, 6, 7, 4, 6, 3, 7,            //
      3, 1, 7, 6, 5, 4, 7, 3, 6, 2, 7, 5;
  return mesh;
}

// The tetrahedron with corners 0, (1,0,0), (0,2,0), (0,0,3), wound outward. Its faces have
// areas 1 (z = 0), 3 (x = 0), 1.5 (y = 0) and 3.5 (slanted): 9 in all.
TriangleMesh corner_tetrahedron() {
  TriangleMesh mesh;
  mesh.vertices.resize(3, 4);
  mesh.vertices << 0, 1, 0, 0,  //
      0, 0, 2, 0,               //
      0, 0, 0, 3;
  mesh.faces.resize(3, 4);
  mesh.faces << 0, 0, 0, 1,  //
      2, 3, 1, 2,            //
      1, 2, 3, 3;
  return mesh;
}

TriangleMesh flipped(TriangleMesh mesh) {
  mesh.faces.row(1).swap(mesh.faces.row(2));
  return mesh;
}

TEST(TriangleMeshTest, AreaAndVolumeOfCube) {
  const TriangleMesh cube = unit_cube();
  EXPECT_NEAR(surface_area(cube), 6.0, 1e-12);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  EXPECT_NEAR(signed_volume(flipped(cube)), -1.0, 1e-12);
}

TEST(TriangleMeshTest, VolumeDoesNotDependOnWhereTheMeshIs) {
  TriangleMesh far = unit_cube();
  far.vertices.colwise() += Eigen::Vector3d(1e6, -2e6, 3e6);
  EXPECT_NEAR(signed_volume(far), 1.0, 1e-9);
  EXPECT_NEAR(surface_area(far), 6.0, 1e-9);
}

TEST(TriangleMeshTest, AreaAndVolumeOfTetrahedron) {
  const TriangleMesh tetrahedron = corner_tetrahedron();
  EXPECT_NEAR(surface_area(tetrahedron), 9.0, 1e-12);
  EXPECT_NEAR(signed_volume(tetrahedron), 1.0, 1e-12);  // 1 * 2 * 3 / 6
}

TEST(TriangleMeshTest, SamplesLieOnTheSurfaceWithInwardAxisNormals) {
  Random rng(7);
  const SurfaceSample sample = sample_surface(unit_cube(), 2000, rng);
  EXPECT_FALSE(sample.winding_was_inward);
  ASSERT_EQ(sample.points.size(), 2000);
  ASSERT_EQ(sample.points.normals.cols(), 2000);
  for (Eigen::Index i = 0; i < sample.points.size(); ++i) {
    const Eigen::Vector3d p = sample.points.positions.col(i);
    const Eigen::Vector3d n = sample.points.normals.col(i);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    // On one face of the cube, with the normal along that face's axis pointing to the centre.
    Eigen::Index axis;
    n.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(std::abs(n(axis)), 1.0, 1e-12);
    EXPECT_NEAR(p(axis), n(axis) > 0 ? 0.0 : 1.0, 1e-12);
    EXPECT_TRUE((p.array() >= -1e-12).all() && (p.array() <= 1 + 1e-12).all());
    EXPECT_GT(n.dot(Eigen::Vector3d::Constant(0.5) - p), 0.0);
  }
  EXPECT_NO_THROW(validate_point_set(sample.points));
}

TEST(TriangleMeshTest, InwardWindingIsDetectedAndGivesTheSameNormals) {
  Random rng_outward(11);
  Random rng_inward(11);
  const SurfaceSample outward = sample_surface(unit_cube(), 500, rng_outward);
  const SurfaceSample inward = sample_surface(flipped(unit_cube()), 500, rng_inward);
  EXPECT_FALSE(outward.winding_was_inward);
  EXPECT_TRUE(inward.winding_was_inward);
  // Same areas, same draws: the same faces are picked, with the same inward normals.
  EXPECT_TRUE(outward.points.normals.isApprox(inward.points.normals, 1e-12));
}

// Faces are picked in proportion to their area: each face's count is binomial.
TEST(TriangleMeshTest, FacesArePickedInProportionToTheirArea) {
  const TriangleMesh tetrahedron = corner_tetrahedron();
  constexpr Eigen::Index kSamples = 40000;
  Random rng(2024);
  const SurfaceSample sample = sample_surface(tetrahedron, kSamples, rng);
  const Eigen::Matrix<double, 3, 4> inward_normals =
      (Eigen::Matrix<double, 3, 4>() << 0, 1, 0, -6, 0, 0, 1, -3, 1, 0, 0, -2).finished();
  const double areas[4] = {1.0, 3.0, 1.5, 3.5};
  int counts[4] = {0, 0, 0, 0};
  for (Eigen::Index i = 0; i < kSamples; ++i) {
    int face = -1;
    for (int f = 0; f < 4; ++f) {
      if (sample.points.normals.col(i).isApprox(inward_normals.col(f).normalized(), 1e-9)) face = f;
    }
    ASSERT_GE(face, 0) << "normal of sample " << i << " is no face normal";
    ++counts[face];
  }
  for (int f = 0; f < 4; ++f) {
    const double p = areas[f] / 9.0;
    const double expected = kSamples * p;
    const double sigma = std::sqrt(kSamples * p * (1 - p));
    EXPECT_NEAR(counts[f], expected, 4 * sigma) << "face " << f;
  }
}

// Within a triangle the points are uniform: each of the 4 triangles cut by the edge midpoints
// (one per corner, where that corner's barycentric coordinate is >= 1/2, and the middle one)
// gets a quarter of them. Without the sqrt the corner at a would get 1/2.
TEST(TriangleMeshTest, PointsAreUniformWithinATriangle) {
  const TriangleMesh tetrahedron = corner_tetrahedron();
  constexpr Eigen::Index kSamples = 40000;
  Random rng(99);
  const SurfaceSample sample = sample_surface(tetrahedron, kSamples, rng);
  // Face 0 is the triangle (0,0), (0,2), (1,0) in the plane z = 0.
  int counts[4] = {0, 0, 0, 0};
  int on_face = 0;
  for (Eigen::Index i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d p = sample.points.positions.col(i);
    if (std::abs(p.z()) > 1e-12 || sample.points.normals(2, i) < 0.5) continue;
    ++on_face;
    // Barycentric coordinates for corners (1,0) and (0,2); the origin gets the rest.
    const double bx = p.x();
    const double by = p.y() / 2.0;
    const double b0 = 1.0 - bx - by;
    if (b0 >= 0.5) {
      ++counts[0];
    } else if (bx >= 0.5) {
      ++counts[1];
    } else if (by >= 0.5) {
      ++counts[2];
    } else {
      ++counts[3];
    }
  }
  ASSERT_GT(on_face, 4000);
  const double sigma = std::sqrt(on_face * 0.25 * 0.75);
  for (int part = 0; part < 4; ++part) {
    EXPECT_NEAR(counts[part], on_face / 4.0, 4 * sigma) << "part " << part;
  }
}

TEST(TriangleMeshTest, ZeroAreaFacesAreNeverPicked) {
  TriangleMesh mesh = unit_cube();
  // Degenerate faces first, in the middle and last (the last one also guards the end of the
  // cumulative table).
  TriangleMesh with_degenerate;
  with_degenerate.vertices = mesh.vertices;
  with_degenerate.faces.resize(3, 15);
  with_degenerate.faces.col(0) << 0, 0, 0;
  with_degenerate.faces.middleCols(1, 6) = mesh.faces.leftCols(6);
  with_degenerate.faces.col(7) << 1, 1, 2;
  with_degenerate.faces.middleCols(8, 6) = mesh.faces.rightCols(6);
  with_degenerate.faces.col(14) << 0, 1, 1;
  Random rng(5);
  const SurfaceSample sample = sample_surface(with_degenerate, 5000, rng);
  EXPECT_NO_THROW(validate_point_set(sample.points));
}

TEST(TriangleMeshTest, SameSeedSameSample) {
  Random a(123);
  Random b(123);
  Random c(124);
  const SurfaceSample first = sample_surface(corner_tetrahedron(), 100, a);
  const SurfaceSample second = sample_surface(corner_tetrahedron(), 100, b);
  const SurfaceSample other = sample_surface(corner_tetrahedron(), 100, c);
  EXPECT_EQ(first.points.positions, second.points.positions);
  EXPECT_EQ(first.points.normals, second.points.normals);
  EXPECT_NE(first.points.positions, other.points.positions);
}

TEST(TriangleMeshTest, RejectsEmptyMesh) {
  Random rng(1);
  const TriangleMesh empty;
  EXPECT_THAT([&] { sample_surface(empty, 10, rng, "object 'box'"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("object 'box': has no faces")));
  EXPECT_THAT([&] { surface_area(empty); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("mesh: has no faces")));
  EXPECT_THAT([&] { signed_volume(empty); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("has no faces")));
}

TEST(TriangleMeshTest, RejectsFaceIndexOutOfRange) {
  Random rng(1);
  TriangleMesh mesh = unit_cube();
  mesh.faces(2, 5) = 8;
  EXPECT_THAT([&] { sample_surface(mesh, 10, rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("face 5 refers to vertex 8 but there are 8 vertices")));
  mesh.faces(2, 5) = -1;
  EXPECT_THAT([&] { signed_volume(mesh); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("face 5 refers to vertex -1")));
}

TEST(TriangleMeshTest, RejectsNonFiniteVertex) {
  Random rng(1);
  TriangleMesh mesh = unit_cube();
  mesh.vertices(1, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(
      [&] { sample_surface(mesh, 10, rng); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("vertex 3 is not finite (1, nan, 0)")));
  mesh.vertices(1, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { surface_area(mesh); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("vertex 3 is not finite")));
}

TEST(TriangleMeshTest, RejectsZeroArea) {
  Random rng(1);
  TriangleMesh mesh;
  mesh.vertices.resize(3, 3);
  mesh.vertices << 0, 1, 2, 0, 0, 0, 0, 0, 0;  // collinear
  mesh.faces.resize(3, 2);
  mesh.faces << 0, 0, 1, 2, 2, 1;
  EXPECT_THAT(
      [&] { sample_surface(mesh, 10, rng, "object 'line'"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("object 'line': has zero surface area")));
}

TEST(TriangleMeshTest, RejectsSurfaceThatEnclosesNoVolume) {
  Random rng(1);
  TriangleMesh square;  // the unit square in z = 0, seen from both sides
  square.vertices.resize(3, 4);
  square.vertices << 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0;
  square.faces.resize(3, 2);
  square.faces << 0, 0, 1, 2, 2, 3;
  EXPECT_THAT([&] { sample_surface(square, 10, rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("encloses no volume (signed volume 0 for surface area 1); cannot tell "
                            "inward from outward")));
  TriangleMesh two_sided = square;
  two_sided.faces.conservativeResize(3, 4);
  two_sided.faces.rightCols(2) = flipped(square).faces;
  EXPECT_THAT([&] { sample_surface(two_sided, 10, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("encloses no volume")));
}

TEST(TriangleMeshTest, RejectsTooFewPoints) {
  Random rng(1);
  EXPECT_THAT([&] { sample_surface(unit_cube(), 3, rng, "object 'cube'"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "object 'cube': cannot sample 3 points; a 4-finger grasp needs at least 4")));
  EXPECT_THAT([&] { sample_surface(unit_cube(), -1, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("cannot sample -1 points")));
}

}  // namespace
}  // namespace graspga
