#include "core/search/hand_constraints.h"

#include <gtest/gtest.h>

#include "tests/common/test_objects.h"

namespace graspga {
namespace {

PointSet line_of_points() {
  // Points at x = 0, 1, ..., 5 on the x axis, normals alternating -z and +x.
  PointSet points;
  points.positions.resize(3, 6);
  points.normals.resize(3, 6);
  for (int i = 0; i < 6; ++i) {
    points.positions.col(i) = Eigen::Vector3d(i, 0, 0);
    points.normals.col(i) = i % 2 == 0 ? Eigen::Vector3d(0, 0, -1) : Eigen::Vector3d(1, 0, 0);
  }
  return points;
}

TEST(HandConstraintsTest, RegionsAndTheApproachConeExcludePoints) {
  const PointSet points = line_of_points();
  HandConstraints c;
  EXPECT_EQ(allowed_points(c, points).size(), 6u);
  c.excluded_halfspaces.push_back({Eigen::Vector3d(1, 0, 0), 3.5});  // x > 3.5
  EXPECT_EQ(allowed_points(c, points), (std::vector<std::int32_t>{0, 1, 2, 3}));
  c.excluded_boxes.push_back({Eigen::Vector3d(0.5, -1, -1), Eigen::Vector3d(1, 1, 1)});  // x = 1
  EXPECT_EQ(allowed_points(c, points), (std::vector<std::int32_t>{0, 2, 3}));
  c.approach = ApproachCone{Eigen::Vector3d(0, 0, -2), 30.0};  // normals near -z
  EXPECT_EQ(allowed_points(c, points), (std::vector<std::int32_t>{0, 2}));
  // The boundaries: a point on the plane is kept, one on the box's face is excluded.
  HandConstraints edge;
  edge.excluded_halfspaces.push_back({Eigen::Vector3d(1, 0, 0), 2.0});
  edge.excluded_boxes.push_back({Eigen::Vector3d(4, 0, 0), Eigen::Vector3d(9, 0, 0)});
  EXPECT_EQ(allowed_points(edge, points), (std::vector<std::int32_t>{0, 1, 2}));
}

TEST(HandConstraintsTest, PairLimitsAreOnEveryPairOfContacts) {
  const PointSet points = line_of_points();
  HandConstraints c;
  c.max_span = 3.0;
  EXPECT_TRUE(pairs_allowed(c, points.positions, Grasp{0, 1, 3}));
  EXPECT_FALSE(pairs_allowed(c, points.positions, Grasp{0, 1, 4}));
  c.min_separation = 1.5;
  EXPECT_FALSE(pairs_allowed(c, points.positions, Grasp{0, 1, 3}));
  EXPECT_TRUE(pairs_allowed(c, points.positions, Grasp{0, 2}));
  EXPECT_EQ(constraint_violation(c, points, Grasp{0, 1, 3}),
            "contacts 0 and 1 are 1 apart, below min_separation 1.5");
  EXPECT_EQ(constraint_violation(c, points, Grasp{0, 2, 5}),
            "contacts 0 and 5 are 5 apart, above max_span 3");
  EXPECT_EQ(constraint_violation(c, points, Grasp{0, 3, 9}), "index 9 is outside the 6 points");
  c.approach = ApproachCone{Eigen::Vector3d(0, 0, -1), 10.0};
  EXPECT_EQ(constraint_violation(c, points, Grasp{0, 3, 2}),
            "point 3's normal is more than 10 deg from the approach direction");
  c.approach.reset();
  c.excluded_boxes.push_back({Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(2, 0, 0)});
  EXPECT_EQ(constraint_violation(c, points, Grasp{0, 2, 3}), "point 2 is in excluded box 0");
  EXPECT_EQ(constraint_violation(c, points, Grasp{0, 3}), "");
}

TEST(HandConstraintsTest, InvalidConstraintsAreNamed) {
  const auto message = [](const HandConstraints& c) {
    try {
      validate_hand_constraints(c);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("valid");
  };
  HandConstraints c;
  EXPECT_EQ(message(c), "valid");
  c.max_span = -1;
  EXPECT_EQ(message(c), "max_span: -1 is not a finite length >= 0 (0: no limit)");
  c.max_span = 0.1;
  c.min_separation = 0.2;
  EXPECT_EQ(message(c),
            "min_separation: 0.2 is above max_span 0.1: no two contacts could keep both");
  c.min_separation = 0;
  c.excluded_halfspaces.push_back({Eigen::Vector3d::Zero(), 1});
  EXPECT_EQ(message(c), "exclude_halfspace[0]: the normal is zero");
  c.excluded_halfspaces.clear();
  c.excluded_boxes.push_back({Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(1, 1, 1)});
  EXPECT_EQ(message(c), "exclude_box[0]: y0 = 2 is above y1 = 1");
  c.excluded_boxes.clear();
  c.approach = ApproachCone{Eigen::Vector3d(0, 0, 1), 181};
  EXPECT_EQ(message(c), "approach: 181 deg is outside (0, 180]");
  c.approach = ApproachCone{Eigen::Vector3d(0, 0, 0), 10};
  EXPECT_EQ(message(c), "approach: the direction must be finite and not zero");
}

}  // namespace
}  // namespace graspga
