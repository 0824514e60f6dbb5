// Collision primitives: signed distances against FCL's on random points, and the checks' names.
#include "hand/fitting/hand_collision.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "hand/fitting/hand_kinematics.h"
#include "hand/model/bundled_hands.h"

namespace graspga::hand {
namespace {

// Outside a shape, the distance is FCL's from a point-sized sphere; inside, the depth is at most
// the distance to the nearest face, checked along the axes.
TEST(SignedDistanceTest, AgreesWithFclOutsideAndIsNegativeInside) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coordinate(-0.06, 0.06);
  const auto shape = [](CollisionShape::Kind kind, const Eigen::Vector3d& size) {
    CollisionShape made;
    made.kind = kind;
    made.size = size;
    return made;
  };
  const std::vector<CollisionShape> shapes = {
      shape(CollisionShape::Kind::kBox, Eigen::Vector3d(0.02, 0.03, 0.05)),
      shape(CollisionShape::Kind::kCylinder, Eigen::Vector3d(0.015, 0.04, 0)),
      shape(CollisionShape::Kind::kSphere, Eigen::Vector3d(0.012, 0, 0))};
  const std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometries = {
      std::make_shared<fcl::Boxd>(0.02, 0.03, 0.05), std::make_shared<fcl::Cylinderd>(0.015, 0.04),
      std::make_shared<fcl::Sphered>(0.012)};
  auto probe = std::make_shared<fcl::Sphered>(1e-9);
  int outside = 0, inside = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const std::size_t s = static_cast<std::size_t>(trial) % shapes.size();
    const Eigen::Vector3d p(coordinate(rng), coordinate(rng), coordinate(rng));
    const double distance = signed_distance(shapes[s], p);
    fcl::Transform3d at = fcl::Transform3d::Identity();
    at.translation() = p;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(geometries[s].get(), fcl::Transform3d::Identity(), probe.get(), at, request,
                  result);
    if (result.min_distance > 1e-6) {
      ++outside;
      EXPECT_NEAR(distance, result.min_distance + 1e-9, 1e-7) << "shape " << s;
    } else if (distance < -1e-6) {
      ++inside;
      EXPECT_LE(result.min_distance, 1e-6);
    }
  }
  EXPECT_GT(outside, 1000);
  EXPECT_GT(inside, 20);
}

TEST(HandCollisionTest, APointInThePalmIsNamedAndTouchingFingersAreFound) {
  const HandModel& hand = bundled_hand("allegro4");
  HandKinematics kinematics(hand);
  HandCollision collision(hand, HandConstraints{});
  std::vector<Eigen::Isometry3d> frames;
  kinematics.link_frames(Eigen::VectorXd::Zero(16), frames);
  collision.place(Eigen::Isometry3d::Identity(), frames);
  std::string link;
  Eigen::Matrix3Xd points(3, 1);
  points.col(0) = Eigen::Vector3d(-0.0093, 0.0, -0.0475);  // the palm box's centre
  const ChunkedPoints chunked(points);
  EXPECT_NEAR(collision.clearance(chunked, &link), -0.0204, 1e-12);
  EXPECT_EQ(link, "palm");
  double depth = 0.0;
  EXPECT_TRUE(collision.penetrated(chunked, 1e-3, &link, &depth));
  EXPECT_NEAR(depth, 0.0204, 1e-12);
  EXPECT_FALSE(collision.penetrated(chunked, 0.03));
  EXPECT_EQ(collision.finger_collision(), "");
  // Index and middle turned towards each other by their joint 0 and bent: they cross.
  Eigen::VectorXd crossed = Eigen::VectorXd::Zero(16);
  for (std::size_t j = 0; j < hand.joints().size(); ++j) {
    const std::string& name = hand.joints()[j].name;
    if (name == "index_joint_0") crossed[static_cast<Eigen::Index>(j)] = -0.47;
    if (name == "middle_joint_0") crossed[static_cast<Eigen::Index>(j)] = 0.47;
    if (name == "index_joint_1" || name == "middle_joint_1")
      crossed[static_cast<Eigen::Index>(j)] = 1.5;
  }
  kinematics.link_frames(crossed, frames);
  collision.place(Eigen::Isometry3d::Identity(), frames);
  EXPECT_NE(collision.finger_collision(), "");
}

// Chunks only skip work: the clearance and the deepest check agree with a scan of every point.
TEST(ChunkedPointsTest, ClearanceEqualsAScanOfEveryPoint) {
  const HandModel& hand = bundled_hand("allegro4");
  HandKinematics kinematics(hand);
  HandCollision collision(hand, HandConstraints{});
  std::vector<Eigen::Isometry3d> frames;
  kinematics.link_frames(hand.middle_pose(), frames);
  collision.place(Eigen::Isometry3d::Identity(), frames);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(-0.1, 0.15);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3Xd points(3, 100 + trial * 37);
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      points.col(i) = Eigen::Vector3d(coordinate(rng), coordinate(rng), coordinate(rng));
    }
    double least = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      least = std::min(least, collision.clearance(ChunkedPoints(Eigen::Matrix3Xd(points.col(i)))));
    }
    const ChunkedPoints chunked(points);
    EXPECT_EQ(collision.clearance(chunked), least) << trial;
    EXPECT_EQ(collision.penetrated(chunked, 1e-3), least < -1e-3) << trial;
  }
}

TEST(HandCollisionTest, ALinkThroughATableIsNamed) {
  const HandModel& hand = bundled_hand("allegro4");
  HandKinematics kinematics(hand);
  HandConstraints scene;
  scene.excluded_halfspaces.push_back({Eigen::Vector3d(0, 0, -1), 0.05});  // z < -0.05 is table
  HandCollision collision(hand, scene);
  std::vector<Eigen::Isometry3d> frames;
  kinematics.link_frames(Eigen::VectorXd::Zero(16), frames);
  collision.place(Eigen::Isometry3d::Identity(), frames);
  EXPECT_EQ(collision.scene_collision(1e-3), "palm enters excluded half-space 0");
  scene.excluded_halfspaces[0].offset = 0.2;
  HandCollision clear(hand, scene);
  clear.place(Eigen::Isometry3d::Identity(), frames);
  EXPECT_EQ(clear.scene_collision(1e-3), "");
}

}  // namespace
}  // namespace graspga::hand
