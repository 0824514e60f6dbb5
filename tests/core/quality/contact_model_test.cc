#include "core/quality/contact_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/common/random.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(ContactModelTest, FrictionCoefficientIsTanOfHalfAngle) {
  ContactModel model;
  EXPECT_DOUBLE_EQ(model.friction_coefficient(), std::tan(10.0 * M_PI / 180.0));
  model.friction_half_angle_deg = 45.0;
  EXPECT_NEAR(model.friction_coefficient(), 1.0, 1e-15);
}

TEST(ContactModelTest, ValidatesHalfAngleAndEdges) {
  ContactModel model;
  model.friction_half_angle_deg = 90.0;
  EXPECT_THAT([&] { validate_contact_model(model); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("half-angle 90.000000 degrees is outside [0, 90)")));
  model.friction_half_angle_deg = -1.0;
  EXPECT_THAT([&] { validate_contact_model(model); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("outside [0, 90)")));
  model.friction_half_angle_deg = std::nan("");
  EXPECT_THAT([&] { validate_contact_model(model); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("half-angle")));
  model = ContactModel{};
  model.cone_edges = 2;
  EXPECT_THAT([&] { validate_contact_model(model); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("cone edges 2 is outside [3, 64]")));
}

TEST(ContactModelTest, ParsesMetricNames) {
  EXPECT_EQ(parse_quality_metric("l1"), QualityMetric::kL1);
  EXPECT_EQ(parse_quality_metric("Linf"), QualityMetric::kLinf);
  EXPECT_EQ(to_string(QualityMetric::kLinf), "Linf");
  EXPECT_THAT([] { parse_quality_metric("l2"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown quality metric 'l2'")));
}

TEST(ContactModelTest, TangentsFollowTheDocumentedConvention) {
  Random rng(7);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d n =
        Eigen::Vector3d(rng.uniform01() - 0.5, rng.uniform01() - 0.5, rng.uniform01() - 0.5)
            .normalized();
    Eigen::Vector3d t1, t2;
    contact_tangents(n, t1, t2);
    const Eigen::Vector3d a =
        std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    EXPECT_LT((t1 - n.cross(a).normalized()).norm(), 1e-15);
    EXPECT_LT((t2 - n.cross(t1)).norm(), 1e-15);
    EXPECT_NEAR(t1.dot(n), 0.0, 1e-15);
    EXPECT_NEAR(t2.dot(n), 0.0, 1e-15);
    EXPECT_NEAR(t2.norm(), 1.0, 1e-15);
  }
}

TEST(ContactModelTest, ConeEdgesHaveUnitNormalComponentAndTheFrictionAngle) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
  const double mu = std::tan(10.0 * M_PI / 180.0);
  Eigen::Matrix3Xd edges;
  friction_cone_edges(n, mu, 8, edges);
  ASSERT_EQ(edges.cols(), 8);
  Eigen::Vector3d t1, t2;
  contact_tangents(n, t1, t2);
  for (int j = 0; j < 8; ++j) {
    EXPECT_NEAR(edges.col(j).dot(n), 1.0, 1e-15);
    const double angle = std::acos(edges.col(j).normalized().dot(n));
    EXPECT_NEAR(angle, 10.0 * M_PI / 180.0, 1e-12);
  }
  // Edge 0 lies along t1, edge 2 of 8 along t2.
  EXPECT_LT((edges.col(0) - (n + mu * t1)).norm(), 1e-15);
  EXPECT_LT((edges.col(2) - (n + mu * t2)).norm(), 1e-15);
}

TEST(ContactModelTest, WrenchIsForceAndScaledTorqueAboutTheCentroid) {
  PointSet set = testing::ellipsoid_points(50, 2.0, 1.0, 0.5, 3);
  const WrenchFrame frame = make_wrench_frame(set.positions);
  EXPECT_LT((frame.centroid - set.positions.rowwise().mean()).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(frame.torque_scale,
                   (set.positions.colwise() - frame.centroid).colwise().norm().maxCoeff());
  ContactModel model;
  const Grasp grasp{0, 1, 2, 3};
  const auto w = grasp_wrenches(set, frame, model, grasp);
  ASSERT_EQ(w.cols(), 4 * model.cone_edges);
  Eigen::Matrix3Xd edges;
  friction_cone_edges(set.normals.col(2), model.friction_coefficient(), model.cone_edges, edges);
  for (int j = 0; j < model.cone_edges; ++j) {
    const Eigen::Vector3d f = edges.col(j);
    const Eigen::Vector3d torque =
        (set.positions.col(2) - frame.centroid).cross(f) / frame.torque_scale;
    EXPECT_LT((w.col(2 * model.cone_edges + j).head<3>() - f).norm(), 1e-15);
    EXPECT_LT((w.col(2 * model.cone_edges + j).tail<3>() - torque).norm(), 1e-15);
  }
}

TEST(ContactModelTest, RejectsIndicesOutsideThePointSet) {
  PointSet set = testing::sphere_points(10, 1);
  const WrenchFrame frame = make_wrench_frame(set.positions);
  EXPECT_THAT(
      [&] {
        grasp_wrenches(set, frame, ContactModel{}, Grasp{0, 1, 2, 10});
      },
      ThrowsMessage<std::out_of_range>(HasSubstr("grasp index 10 is outside the 10 points")));
  EXPECT_THAT(
      [&] {
        grasp_wrenches(set, frame, ContactModel{}, Grasp{-1, 1, 2, 3});
      },
      ThrowsMessage<std::out_of_range>(HasSubstr("grasp index -1")));
}

TEST(ContactModelTest, CoincidentPointsHaveNoFrame) {
  Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 5);
  EXPECT_THAT([&] { make_wrench_frame(same); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("all points coincide")));
}

TEST(ContactModelTest, MinkowskiSetHasEveryChoiceSum) {
  PointSet set = testing::sphere_points(10, 2);
  ContactModel model;
  model.cone_edges = 4;
  const auto primitive = grasp_wrenches(set, make_wrench_frame(set.positions), model, {0, 1, 2, 3});
  const auto sums = minkowski_wrenches(primitive, 4);
  ASSERT_EQ(sums.cols(), 625);
  EXPECT_EQ(sums.col(0).norm(), 0.0);  // all four choose the zero wrench
  // Choice (a, b, c, d) = (1, 0, 2, 4) is column ((1 * 5 + 0) * 5 + 2) * 5 + 4.
  const Eigen::Matrix<double, 6, 1> expected =
      primitive.col(0) + primitive.col(2 * 4 + 1) + primitive.col(3 * 4 + 3);
  EXPECT_LT((sums.col(((1 * 5 + 0) * 5 + 2) * 5 + 4) - expected).norm(), 1e-15);
}

TEST(ContactModelTest, DetectsRepeatedIndices) {
  EXPECT_FALSE(has_repeated_index({0, 1, 2, 3}));
  EXPECT_TRUE(has_repeated_index({0, 1, 2, 0}));
  EXPECT_TRUE(has_repeated_index({5, 5, 2, 3}));
}

}  // namespace
}  // namespace graspga
