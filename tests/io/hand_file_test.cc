// Hands from files: a description and its URDF beside it, mesh collision geometry read with
// assimp as its convex hull, and every file problem named.
#include "io/hand_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hand/fitting/hand_collision.h"
#include "hand/fitting/hand_kinematics.h"
#include "io/convex_hull.h"
#include "temp_dir_test.h"
#include "tests/common/test_hands.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// An ASCII STL of the axis-aligned cube [-h, h]^3 (12 outward triangles).
std::string cube_stl(double h) {
  const double c[8][3] = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h},
                          {-h, -h, h},  {h, -h, h},  {h, h, h},  {-h, h, h}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::string text = "solid cube\n";
  for (const auto& f : faces) {
    text += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      text += "   vertex " + std::to_string(c[f[k]][0]) + " " + std::to_string(c[f[k]][1]) + " " +
              std::to_string(c[f[k]][2]) + "\n";
    }
    text += "  endloop\n endfacet\n";
  }
  return text + "endsolid cube\n";
}

/// The pinch hand (tests/common/test_hands.h) with each tip the mesh `mesh`, scaled 1 1 2.
std::string pinch_urdf(const std::string& mesh) {
  return testing::pinch_urdf("<collision><geometry><mesh filename=\"" + mesh +
                             "\" scale=\"1 1 2\"/></geometry></collision>");
}

const char* const kPinch = testing::kPinchDescription;

class HandFileTest : public testing::TempDirTest {};

TEST_F(HandFileTest, AMeshLinkIsItsConvexHullScaled) {
  write("cube.stl", cube_stl(0.005));
  write("pinch.urdf", pinch_urdf("cube.stl"));
  const auto hand = load_hand(write("pinch.yaml", kPinch));
  ASSERT_EQ(hand->name(), "pinch");
  const hand::CollisionShape* shape = nullptr;
  for (const auto& link : hand->links()) {
    if (link.name == "a_tip") shape = &link.shapes.at(0);
  }
  ASSERT_NE(shape, nullptr);
  EXPECT_EQ(shape->kind, hand::CollisionShape::Kind::kConvex);
  EXPECT_EQ(shape->hull.faces.cols(), 12);  // a cube's hull: 6 faces of 2 triangles
  // 5 mm in x and y, 10 mm in z (scale 1 1 2): the centre is 5 mm deep (to assimp's single
  // precision).
  EXPECT_NEAR(hand::signed_distance(*shape, Eigen::Vector3d::Zero()), -0.005, 1e-9);
  EXPECT_NEAR(hand::signed_distance(*shape, Eigen::Vector3d(0, 0, 0.013)), 0.003, 1e-9);
  EXPECT_NEAR(hand::signed_distance(*shape, Eigen::Vector3d(0.004, 0, 0)), -0.001, 1e-9);
  // Placed: a point in a tip is found, and the two tips touch once the fingers meet (FCL).
  hand::HandKinematics kinematics(*hand);
  hand::HandCollision collision(*hand, HandConstraints{});
  std::vector<Eigen::Isometry3d> frames;
  kinematics.link_frames(Eigen::VectorXd::Zero(2), frames);
  collision.place(Eigen::Isometry3d::Identity(), frames);
  EXPECT_EQ(collision.finger_collision(), "");
  std::string link;
  EXPECT_NEAR(collision.clearance(
                  hand::ChunkedPoints(Eigen::Matrix3Xd(Eigen::Vector3d(0, 0.02, 0))), &link),
              -0.005, 1e-9);
  EXPECT_EQ(link, "a_tip");
  write("close.urdf", [] {
    std::string urdf = pinch_urdf("cube.stl");
    urdf.replace(urdf.find("0 -0.02 0"), 9, "0 0.012 0");  // 8 mm apart, 10 mm wide: overlapping
    return urdf;
  }());
  std::string close = kPinch;
  close.replace(close.find("pinch.urdf"), 10, "close.urdf");
  const auto touching = load_hand(write("close.yaml", close));
  hand::HandKinematics touching_kinematics(*touching);
  hand::HandCollision touching_collision(*touching, HandConstraints{});
  touching_kinematics.link_frames(Eigen::VectorXd::Zero(2), frames);
  touching_collision.place(Eigen::Isometry3d::Identity(), frames);
  EXPECT_THAT(touching_collision.finger_collision(),
              ::testing::AnyOf("a_tip and b_tip", "b_tip and a_tip"));
}

TEST_F(HandFileTest, FileProblemsAreNamed) {
  EXPECT_THAT([&] { load_hand(dir_.string() + "/none.yaml"); },
              ThrowsMessage<hand::HandModelError>(
                  HasSubstr("hand description '" + dir_.string() + "/none.yaml' does not exist")));
  const std::string yaml = write("pinch.yaml", kPinch);
  EXPECT_THAT([&] { load_hand(yaml); },
              ThrowsMessage<hand::HandModelError>(HasSubstr(
                  "URDF of hand 'pinch' '" + dir_.string() + "/pinch.urdf' does not exist")));
  write("pinch.urdf", pinch_urdf("missing.stl"));
  EXPECT_THAT([&] { load_hand(yaml); },
              ThrowsMessage<hand::HandModelError>(HasSubstr("missing.stl")));
  write("pinch.urdf", pinch_urdf("package://hands/cube.stl"));
  EXPECT_THAT([&] { load_hand(yaml); },
              ThrowsMessage<hand::HandModelError>(HasSubstr(
                  "mesh 'package://hands/cube.stl': package:// needs a ROS package path")));
  write("bad.yaml", "name: pinch\nurdf: pinch.urdf\n");
  EXPECT_THAT([&] { load_hand(dir_.string() + "/bad.yaml"); },
              ThrowsMessage<hand::HandModelError>(dir_.string() +
                                                  "/bad.yaml: hand 'pinch': missing key 'palm'"));
}

TEST(ConvexHullTest, FlatPointsHaveNoHull) {
  Eigen::Matrix3Xd square(3, 4);
  square << 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0;
  EXPECT_THAT([&] { convex_hull(square, "mesh 'flat.stl'"); },
              ThrowsMessage<std::invalid_argument>(
                  "mesh 'flat.stl': its points are flat (no convex hull of volume)"));
  Eigen::Matrix3Xd tetrahedron(3, 5);
  tetrahedron << 0, 1, 0, 0, 0.1, 0, 0, 1, 0, 0.1, 0, 0, 0, 1, 0.1;
  const hand::ConvexHull hull = convex_hull(tetrahedron, "t");
  EXPECT_EQ(hull.vertices.cols(), 4);  // the inner point is no vertex
  EXPECT_EQ(hull.faces.cols(), 4);
}

}  // namespace
}  // namespace graspga
