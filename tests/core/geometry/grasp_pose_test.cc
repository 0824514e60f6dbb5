#include "core/geometry/grasp_pose.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/random.h"

namespace graspga {
namespace {

Eigen::Matrix3d axes(const GraspPose& pose) { return pose.orientation.toRotationMatrix(); }

std::vector<Eigen::Vector3d> inward(const std::vector<Eigen::Vector3d>& contacts,
                                    const Eigen::Vector3d& centre) {
  std::vector<Eigen::Vector3d> normals;
  for (const auto& c : contacts) normals.push_back((centre - c).normalized());
  return normals;
}

TEST(GraspPoseTest, IsAtTheCentroidWithAUnitQuaternionOfPositiveW) {
  Random rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int fingers = 3 + trial % 3;
    std::vector<Eigen::Vector3d> contacts;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i = 0; i < fingers; ++i) {
      contacts.emplace_back((2 * rng.uniform01() - 1), (2 * rng.uniform01() - 1),
                            (2 * rng.uniform01() - 1));
      centroid += contacts.back() / fingers;
    }
    const GraspPose pose = grasp_pose(contacts, inward(contacts, Eigen::Vector3d::Zero()));
    EXPECT_LT((pose.position - centroid).norm(), 1e-15) << trial;
    EXPECT_NEAR(pose.orientation.norm(), 1.0, 1e-12) << trial;
    EXPECT_GE(pose.orientation.w(), 0.0) << trial;
    const Eigen::Matrix3d r = axes(pose);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12) << trial;
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << trial;
  }
}

TEST(GraspPoseTest, ThreeContactsGiveZAlongThePlaneNormalTowardsThePush) {
  // Three fingers around a cylinder of axis z at height 2, pushing in and slightly down.
  std::vector<Eigen::Vector3d> contacts = {{1, 0, 2}, {-0.5, 0.8, 2}, {-0.5, -0.9, 2}};
  std::vector<Eigen::Vector3d> normals;
  for (const auto& c : contacts)
    normals.push_back(Eigen::Vector3d(-c.x(), -c.y(), -0.2).normalized());
  const GraspPose pose = grasp_pose(contacts, normals);
  const Eigen::Matrix3d r = axes(pose);
  EXPECT_LT((r.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  // x: in the plane, signed towards the first contact.
  EXPECT_NEAR(r.col(0).z(), 0.0, 1e-12);
  EXPECT_GT(r.col(0).dot(contacts[0] - pose.position), 0.0);
}

TEST(GraspPoseTest, IsInvariantUnderTranslationAndScaling) {
  Random rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Eigen::Vector3d> contacts;
    for (int i = 0; i < 4; ++i) {
      contacts.emplace_back((2 * rng.uniform01() - 1), (2 * rng.uniform01() - 1),
                            (2 * rng.uniform01() - 1));
    }
    const auto normals = inward(contacts, Eigen::Vector3d(0.1, 0.2, 0.3));
    const GraspPose pose = grasp_pose(contacts, normals);
    const Eigen::Vector3d shift(10, -3, 7);
    std::vector<Eigen::Vector3d> moved;
    for (const auto& c : contacts) moved.push_back(2.5 * c + shift);
    const GraspPose other = grasp_pose(moved, normals);
    EXPECT_LT((other.position - (2.5 * pose.position + shift)).norm(), 1e-12) << trial;
    EXPECT_LT(pose.orientation.angularDistance(other.orientation), 1e-9) << trial;
  }
}

TEST(GraspPoseTest, ASmallMoveOfAContactTurnsThePoseLittle) {
  // Stability: away from ties of the spreads, moving a contact by delta turns the frame by
  // O(delta).
  Random rng(8);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Eigen::Vector3d> contacts;
    for (int i = 0; i < 4; ++i) {
      contacts.emplace_back((2 * rng.uniform01() - 1), (2 * rng.uniform01() - 1),
                            (2 * rng.uniform01() - 1));
    }
    const auto normals = inward(contacts, Eigen::Vector3d::Zero());
    const GraspPose pose = grasp_pose(contacts, normals);
    auto moved = contacts;
    moved[2] += Eigen::Vector3d(1e-7, -1e-7, 1e-7);
    const double turn = pose.orientation.angularDistance(grasp_pose(moved, normals).orientation);
    // A tie (sign rule or equal spreads) may flip an axis: rare, and not what this checks.
    if (turn > 1e-3) continue;
    ++checked;
    EXPECT_LT(turn, 1e-4) << trial;
  }
  EXPECT_GT(checked, 280);
}

TEST(GraspPoseTest, DegenerateInputsAreNamed) {
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(grasp_pose(two, two), std::invalid_argument);
  const std::vector<Eigen::Vector3d> same = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  try {
    grasp_pose(same, {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "a grasp pose needs contacts that differ");
  }
}

}  // namespace
}  // namespace graspga
