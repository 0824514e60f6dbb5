#include "viz/viz_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/geometry/grasp_pose.h"
#include "tests/common/test_hands.h"

namespace graspga::viz {
namespace {

Eigen::Vector3d xyz(const geometry_msgs::msg::dds_::Point_& p) { return {p.x(), p.y(), p.z()}; }

// A grasp of 4 contacts on the unit sphere's axes, pushing inwards.
GraspRecord axis_grasp() {
  GraspRecord grasp;
  grasp.indices = Grasp({0, 1, 2, 3});
  grasp.contacts = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  for (const auto& c : grasp.contacts) grasp.normals.push_back(-c);
  grasp.epsilon = 0.123456;
  grasp.pose = grasp_pose(grasp.contacts, grasp.normals);
  return grasp;
}

TEST(VizMode, NamesRoundTripAndBadOnesAreNamed) {
  for (VizMode mode : {VizMode::kOff, VizMode::kBest, VizMode::kAll})
    EXPECT_EQ(parse_viz_mode(to_string(mode)), mode);
  try {
    parse_viz_mode("some");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "viz: 'some' is not one of off, best, all");
  }
}

TEST(PointCloud, IsFloat32XyzAndNormalsInMetres) {
  PointSet points;
  points.positions = Eigen::Matrix3Xd(3, 2);
  points.positions.col(0) << 1000, 0, -500;  // millimetres
  points.positions.col(1) << 0, 2000, 250;
  points.normals = Eigen::Matrix3Xd(3, 2);
  points.normals.col(0) << 0, 0, -1;
  points.normals.col(1) << 1, 0, 0;
  VizFrame frame;
  frame.frame_id = "tray";
  frame.metres_per_unit = 0.001;
  const PointCloud2 cloud = point_cloud(points, frame);
  EXPECT_EQ(cloud.header().frame_id(), "tray");
  ASSERT_EQ(cloud.fields().size(), 6u);
  EXPECT_EQ(cloud.fields()[3].name(), "normal_x");
  EXPECT_EQ(cloud.fields()[3].offset(), 12u);
  EXPECT_EQ(cloud.fields()[5].datatype(), 7);
  EXPECT_EQ(cloud.width(), 2u);
  EXPECT_EQ(cloud.row_step(), 48u);
  ASSERT_EQ(cloud.data().size(), 48u);
  float second[6];
  std::memcpy(second, cloud.data().data() + 24, sizeof second);
  EXPECT_FLOAT_EQ(second[0], 0.0f);
  EXPECT_FLOAT_EQ(second[1], 2.0f);
  EXPECT_FLOAT_EQ(second[2], 0.25f);
  EXPECT_FLOAT_EQ(second[3], 1.0f);
  EXPECT_FLOAT_EQ(second[4], 0.0f);
  EXPECT_FLOAT_EQ(second[5], 0.0f);
  points.normals.resize(3, 0);  // none known: zeros
  std::memcpy(second, point_cloud(points, frame).data().data() + 24, sizeof second);
  EXPECT_EQ(second[3] + second[4] + second[5], 0.0f);
}

TEST(GraspMarkers, ContactsConesAxesAndTextInTheirNamespace) {
  ContactModel model;  // 10 degrees, 8 edges
  VizFrame frame;
  frame.object_size = 2.0;
  MarkerArray out;
  add_grasp_markers(axis_grasp(), model, "graspga/g/best", 1, "best", frame, out);
  ASSERT_EQ(out.markers().size(), 4u);
  const auto& spheres = out.markers()[0];
  EXPECT_EQ(spheres.type(), 7);
  EXPECT_EQ(spheres.ns(), "graspga/g/best");
  EXPECT_DOUBLE_EQ(spheres.scale().x(), 0.05 * 2.0);
  ASSERT_EQ(spheres.points().size(), 4u);
  EXPECT_EQ(xyz(spheres.points()[3]), Eigen::Vector3d(0, 0, -1));
  // Each pyramid face: apex at the contact, its base corners kConeHeight * rho along the inward
  // normal and mu as far sideways.
  const auto& cones = out.markers()[1];
  EXPECT_EQ(cones.type(), 11);
  ASSERT_EQ(cones.points().size(), 4u * 8u * 3u);
  const double mu = std::tan(10.0 * M_PI / 180.0);
  for (std::size_t t = 0; t < 32; ++t) {
    const std::size_t contact = t / 8;
    const Eigen::Vector3d apex = xyz(cones.points()[3 * t]);
    EXPECT_TRUE(apex.isApprox(axis_grasp().contacts[contact]));
    for (int corner = 1; corner < 3; ++corner) {
      const Eigen::Vector3d edge = xyz(cones.points()[3 * t + corner]) - apex;
      const Eigen::Vector3d normal = axis_grasp().normals[contact];
      EXPECT_NEAR(edge.dot(normal), 0.2 * 2.0, 1e-12);
      EXPECT_NEAR((edge - edge.dot(normal) * normal).norm(), mu * 0.4, 1e-12);
    }
  }
  const auto& axes = out.markers()[2];
  EXPECT_EQ(axes.type(), 5);
  ASSERT_EQ(axes.points().size(), 6u);
  EXPECT_EQ(axes.colors()[0].r(), 1.0f);
  EXPECT_EQ(axes.colors()[5].b(), 1.0f);
  EXPECT_NEAR((xyz(axes.points()[1]) - xyz(axes.points()[0])).norm(), 0.25 * 2.0, 1e-12);
  EXPECT_EQ(out.markers()[3].type(), 9);
  EXPECT_EQ(out.markers()[3].text(), "best");
}

TEST(GraspMarkers, LowerRanksArePalerAndMoreTransparent) {
  MarkerArray out;
  for (int rank = 1; rank <= 6; ++rank)
    add_grasp_markers(axis_grasp(), {}, "n", rank, "", VizFrame{}, out);
  for (int rank = 2; rank <= 6; ++rank) {
    const auto& before = out.markers()[4 * (rank - 2)].color();
    const auto& now = out.markers()[4 * (rank - 1)].color();
    EXPECT_LT(now.a(), before.a());
    EXPECT_GT(now.b(), before.b());
  }
  EXPECT_GT(out.markers()[20].color().a(), 0.0f);
}

TEST(ResultMarkers, BestDrawsOneGraspAllEveryOneAndOffNothing) {
  const std::vector<GraspRecord> grasps(3, axis_grasp());
  const auto all = result_markers("g", grasps, VizMode::kAll, {}, nullptr, VizFrame{});
  ASSERT_EQ(all.markers().size(), 12u);
  EXPECT_EQ(all.markers()[0].ns(), "graspga/g/best");
  EXPECT_EQ(all.markers()[4].ns(), "graspga/g/rank_2");
  EXPECT_EQ(all.markers()[11].ns(), "graspga/g/rank_3");
  EXPECT_EQ(all.markers()[3].text(), "#1 eps 0.1235");
  EXPECT_EQ(result_markers("g", grasps, VizMode::kBest, {}, nullptr, VizFrame{}).markers().size(),
            4u);
  EXPECT_TRUE(
      result_markers("g", grasps, VizMode::kOff, {}, nullptr, VizFrame{}).markers().empty());
  const auto none = result_markers("g", {}, VizMode::kAll, {}, nullptr, VizFrame{});
  ASSERT_EQ(none.markers().size(), 4u);  // the feedback's best is deleted
  for (std::int32_t id = 0; id < 4; ++id) {
    EXPECT_EQ(none.markers()[id].action(), 2);
    EXPECT_EQ(none.markers()[id].ns(), "graspga/g/best");
    EXPECT_EQ(none.markers()[id].id(), id);
  }
  VizFrame mm;
  mm.metres_per_unit = 0.001;
  const PoseArray poses = result_poses(grasps, VizMode::kAll, mm);
  ASSERT_EQ(poses.poses().size(), 3u);
  EXPECT_NEAR(poses.poses()[0].position().x(), grasps[0].pose.position.x() * 0.001, 1e-15);
  EXPECT_EQ(result_poses(grasps, VizMode::kBest, mm).poses().size(), 1u);
}

TEST(HandMarkers, EveryCollisionShapeAtItsJointAnglesInMetres) {
  const std::string sphere =
      "<collision><geometry><sphere radius=\"0.01\"/></geometry></collision>";
  const hand::HandModel hand(testing::pinch_urdf(sphere),
                             hand::parse_hand_description(testing::kPinchDescription));
  HandConfiguration configuration;
  configuration.hand = "pinch";
  configuration.palm.position = {1000, 0, 0};  // mm
  configuration.joint_names = {"a", "b"};
  configuration.joint_positions = {0.0, M_PI / 2};  // b turned a quarter about x
  VizFrame frame;
  frame.metres_per_unit = 0.001;
  MarkerArray out;
  add_hand_markers(hand, configuration, "graspga/g/hand", frame, out);
  ASSERT_EQ(out.markers().size(), 2u);
  for (const auto& marker : out.markers()) {
    EXPECT_EQ(marker.type(), 2);
    EXPECT_EQ(marker.ns(), "graspga/g/hand");
    EXPECT_DOUBLE_EQ(marker.scale().x(), 0.02);
  }
  // Tips on their joints' origins, 2 cm either side of the palm along y, a metre along x; b's
  // turned a quarter about x.
  const auto position = [](const Marker& m) {
    return Eigen::Vector3d(m.pose().position().x(), m.pose().position().y(),
                           m.pose().position().z());
  };
  const bool a_first = out.markers()[0].pose().position().y() > 0;
  const Marker& a = out.markers()[a_first ? 0 : 1];
  const Marker& b = out.markers()[a_first ? 1 : 0];
  EXPECT_TRUE(position(a).isApprox(Eigen::Vector3d(1.0, 0.02, 0.0)));
  EXPECT_TRUE(position(b).isApprox(Eigen::Vector3d(1.0, -0.02, 0.0)));
  EXPECT_NEAR(a.pose().orientation().w(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(b.pose().orientation().x()), std::sqrt(0.5), 1e-12);
  // With a hand model and a hand at the best grasp, a result draws it.
  std::vector<GraspRecord> grasps(1, axis_grasp());
  grasps[0].hand = configuration;
  const auto result = result_markers("g", grasps, VizMode::kBest, {}, &hand, frame);
  EXPECT_EQ(result.markers().size(), 6u);
  EXPECT_EQ(result.markers()[5].ns(), "graspga/g/hand");
}

TEST(RateLimiter, AdmitsOneEventPerInterval) {
  RateLimiter limiter(0.1);
  EXPECT_TRUE(limiter.admit(5.0));
  EXPECT_FALSE(limiter.admit(5.05));
  EXPECT_FALSE(limiter.admit(5.0999));
  EXPECT_TRUE(limiter.admit(5.1));
  EXPECT_FALSE(limiter.admit(5.15));
  EXPECT_TRUE(limiter.admit(7.0));
}

}  // namespace
}  // namespace graspga::viz
