#include "core/geometry/normal_estimation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Fraction of columns of `estimated` within `degrees` of `truth` (both unit).
double fraction_within(const Eigen::Matrix3Xd& estimated, const Eigen::Matrix3Xd& truth,
                       double degrees) {
  const double cosine = std::cos(degrees * M_PI / 180.0);
  Eigen::Index close = 0;
  for (Eigen::Index i = 0; i < truth.cols(); ++i)
    close += estimated.col(i).dot(truth.col(i)) >= cosine;
  return static_cast<double>(close) / static_cast<double>(truth.cols());
}

void expect_unit(const Eigen::Matrix3Xd& normals) {
  for (Eigen::Index i = 0; i < normals.cols(); ++i)
    EXPECT_NEAR(normals.col(i).norm(), 1.0, 1e-9) << i;
}

TEST(NormalEstimationTest, SphereNormalsPointInward) {
  PointSet sphere = testing::sphere_points(1500, 3);
  // 5 cm radius away from the origin: nothing may depend on where the object is.
  sphere.positions = (0.05 * sphere.positions).colwise() + Eigen::Vector3d(0.3, -0.2, 1.0);
  const Eigen::Matrix3Xd normals = estimate_inward_normals(sphere.positions);
  ASSERT_EQ(normals.cols(), 1500);
  expect_unit(normals);
  EXPECT_GT(fraction_within(normals, sphere.normals, 10.0), 0.99);
}

TEST(NormalEstimationTest, EllipsoidNormalsPointInward) {
  const PointSet ellipsoid = testing::ellipsoid_points(2000, 0.06, 0.04, 0.03, 4);
  const Eigen::Matrix3Xd normals = estimate_inward_normals(ellipsoid.positions);
  expect_unit(normals);
  EXPECT_GT(fraction_within(normals, ellipsoid.normals, 10.0), 0.99);
}

TEST(NormalEstimationTest, OtherNeighbourCounts) {
  const PointSet ellipsoid = testing::ellipsoid_points(800, 0.06, 0.04, 0.03, 5);
  for (const int neighbors : {8, 30}) {
    const Eigen::Matrix3Xd normals = estimate_inward_normals(ellipsoid.positions, neighbors);
    EXPECT_GT(fraction_within(normals, ellipsoid.normals, 10.0), 0.99) << neighbors;
  }
}

TEST(NormalEstimationTest, FewPointsStillGiveUnitNormals) {
  // Neighbourhoods of 4 and 5 points (CGAL's jet fit needed 6).
  Eigen::Matrix3Xd tetrahedron(3, 4);
  tetrahedron << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  expect_unit(estimate_inward_normals(tetrahedron));
  const PointSet sphere = testing::sphere_points(200, 6);
  expect_unit(estimate_inward_normals(sphere.positions, 4));
}

TEST(NormalEstimationTest, SameInputSameNormals) {
  const PointSet sphere = testing::sphere_points(300, 7);
  EXPECT_EQ(estimate_inward_normals(sphere.positions), estimate_inward_normals(sphere.positions));
}

TEST(NormalEstimationTest, RejectsTooFewPoints) {
  const Eigen::Matrix3Xd three = Eigen::Matrix3Xd::Identity(3, 3);
  EXPECT_THAT(
      [&] { estimate_inward_normals(three); },
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "point cloud for normal estimation: has 3 points; a 4-finger grasp needs at least 4")));
}

TEST(NormalEstimationTest, RejectsTooFewNeighbors) {
  const PointSet sphere = testing::sphere_points(50, 8);
  EXPECT_THAT([&] { estimate_inward_normals(sphere.positions, 2); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("normal estimation: neighbors must be at least 3, got 2")));
}

TEST(NormalEstimationTest, RejectsNonFinitePoints) {
  PointSet sphere = testing::sphere_points(50, 9);
  sphere.positions(1, 17) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(
      [&] { estimate_inward_normals(sphere.positions); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("position of point 17 is not finite")));
}

TEST(NormalEstimationTest, DuplicatesShareTheirTwinsNormal) {
  const PointSet sphere = testing::sphere_points(500, 10);
  Eigen::Matrix3Xd doubled(3, 1000);
  doubled << sphere.positions, sphere.positions;
  const Eigen::Matrix3Xd normals = estimate_inward_normals(doubled);
  EXPECT_EQ(normals.leftCols(500), normals.rightCols(500));
  EXPECT_GT(fraction_within(normals.leftCols(500), sphere.normals, 10.0), 0.99);
}

TEST(NormalEstimationTest, CollinearPointsAreRefusedByName) {
  Eigen::Matrix3Xd line(3, 20);
  for (Eigen::Index i = 0; i < 20; ++i) line.col(i) << 0.01 * i, 0.0, 0.0;
  EXPECT_THAT([&] { estimate_inward_normals(line); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "normal estimation: no normal for point 0: its neighbourhood is degenerate "
                  "(collinear)")));
}

TEST(NormalEstimationTest, TheThreadCountDoesNotChangeTheNormals) {
  const PointSet ellipsoid = testing::ellipsoid_points(30000, 0.06, 0.04, 0.03, 12);
  const Eigen::Matrix3Xd one = estimate_inward_normals(ellipsoid.positions, 18, 1);
  EXPECT_EQ(estimate_inward_normals(ellipsoid.positions, 18, 2), one);
  EXPECT_EQ(estimate_inward_normals(ellipsoid.positions, 18, 5), one);
  EXPECT_GT(fraction_within(one, ellipsoid.normals, 10.0), 0.999);
}

TEST(NormalEstimationTest, SeparateClustersAreEachOrientedInward) {
  // Two spheres apart: two spanning trees, each flipped inward by the centroid rule.
  const PointSet sphere = testing::sphere_points(800, 13);
  Eigen::Matrix3Xd two(3, 1600);
  two << sphere.positions.array() - 3.0, sphere.positions.array() + 3.0;
  Eigen::Matrix3Xd truth(3, 1600);
  truth << sphere.normals, sphere.normals;
  EXPECT_GT(fraction_within(estimate_inward_normals(two), truth, 10.0), 0.99);
}

TEST(NormalEstimationTest, RejectsTooFewDistinctPositions) {
  const Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 10);
  EXPECT_THAT(
      [&] { estimate_inward_normals(same); },
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "normal estimation: only 1 distinct position among 10 points; at least 4 are needed")));
  Eigen::Matrix3Xd three(3, 12);
  three << Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
      Eigen::Matrix3d::Identity();
  EXPECT_THAT(
      [&] { estimate_inward_normals(three); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("only 3 distinct positions among 12 points")));
}

}  // namespace
}  // namespace graspga
