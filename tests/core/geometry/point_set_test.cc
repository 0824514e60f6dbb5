#include "core/geometry/point_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

PointSet tetrahedron() {
  PointSet set;
  set.positions.resize(3, 4);
  set.positions << 1, -1, -1, 1,  //
      1, -1, 1, -1,               //
      1, 1, -1, -1;
  set.normals = -set.positions.colwise().normalized();
  return set;
}

TEST(PointSetTest, AcceptsAValidSet) { EXPECT_NO_THROW(validate_point_set(tetrahedron())); }

TEST(PointSetTest, RejectsFewerThanFourPoints) {
  PointSet set = tetrahedron();
  set.positions.conservativeResize(3, 3);
  set.normals.conservativeResize(3, 3);
  EXPECT_THAT([&] { validate_point_set(set, "object 'x'"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("object 'x': has 3 points; a 4-finger grasp needs at least 4")));
}

TEST(PointSetTest, RejectsNonFinitePositions) {
  PointSet set = tetrahedron();
  set.positions(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { validate_point_set(set); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("position of point 2 is not finite")));
  set.positions(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { validate_positions(set.positions); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("position of point 2 is not finite")));
}

TEST(PointSetTest, RejectsDuplicatePoints) {
  PointSet set = tetrahedron();
  set.positions.col(3) = set.positions.col(1);
  EXPECT_THAT([&] { validate_distinct_positions(set.positions, "object 'x'"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "object 'x': point 3 duplicates point 1 at (-1, -1, 1); remove duplicate "
                  "points")));
  EXPECT_THAT([&] { validate_distinct_positions(set.positions); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("; remove duplicate points")));
  // The core takes coincident points (degenerate geometry); inputs are checked for them.
  EXPECT_NO_THROW(validate_point_set(set));
  set.positions(2, 3) = std::nextafter(set.positions(2, 3), 1e9);  // one ulp apart: distinct
  EXPECT_NO_THROW(validate_distinct_positions(set.positions));
}

TEST(PointSetTest, FindsDuplicatesAmongManyPointsAndSignedZeros) {
  // The hash table's path: 10^5 distinct points pass; two duplicated pairs are reported by the
  // lexicographically first position, as the sort would; -0.0 and 0.0 are one coordinate.
  Eigen::Matrix3Xd many = Eigen::Matrix3Xd::Random(3, 100000);
  EXPECT_NO_THROW(validate_distinct_positions(many));
  many.col(70000) = many.col(123);
  many.col(99999) = many.col(5);
  const Eigen::Index first = many(0, 123) < many(0, 5) ? 123 : 5;
  const Eigen::Index second = first == 123 ? 70000 : 99999;
  EXPECT_THAT(
      [&] { validate_distinct_positions(many); },
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "point " + std::to_string(second) + " duplicates point " + std::to_string(first))));
  Eigen::Matrix3Xd zeros = tetrahedron().positions;
  zeros.col(0) << 0.0, 0.5, 0.0;
  zeros.col(2) << -0.0, 0.5, -0.0;
  EXPECT_THAT([&] { validate_distinct_positions(zeros); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("point 2 duplicates point 0")));
}

TEST(PointSetTest, RejectsMismatchedNormalCount) {
  PointSet set = tetrahedron();
  set.normals.conservativeResize(3, 3);
  EXPECT_THAT([&] { validate_point_set(set); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("has 3 normals for 4 points")));
}

TEST(PointSetTest, RejectsZeroNonFiniteAndNonUnitNormals) {
  PointSet set = tetrahedron();
  set.normals.col(1).setZero();
  EXPECT_THAT([&] { validate_point_set(set); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("normal of point 1 is zero")));
  set.normals.col(1) = Eigen::Vector3d(0, 0, 2);
  EXPECT_THAT([&] { validate_point_set(set); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("normal of point 1 is not unit")));
  set.normals(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { normalized_normals(set.normals); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("normal of point 3 is not finite")));
}

TEST(PointSetTest, NormalizesNormals) {
  Eigen::Matrix3Xd normals(3, 2);
  normals << 3, 0, 0, 0, 4, 2;
  const Eigen::Matrix3Xd unit = normalized_normals(normals);
  EXPECT_NEAR(unit.col(0).norm(), 1.0, 1e-15);
  EXPECT_NEAR(unit(0, 0), 0.6, 1e-15);
  EXPECT_NEAR(unit(2, 1), 1.0, 1e-15);
  normals.col(1).setZero();
  EXPECT_THAT(
      [&] { normalized_normals(normals, "file 'a.xyz'"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("file 'a.xyz': normal of point 1 is zero")));
}

}  // namespace
}  // namespace graspga
