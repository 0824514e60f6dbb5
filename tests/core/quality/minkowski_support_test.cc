#include "core/quality/minkowski_support.h"

#include <gtest/gtest.h>

#include "core/common/random.h"

namespace graspga {
namespace {

TEST(MinkowskiSupportTest, EqualsTheBruteForceSupportOfTheMinkowskiPoints) {
  Random rng(8);
  for (const int m : {3, 4}) {
    Wrenches primitive(6, 4 * m);
    for (Eigen::Index i = 0; i < primitive.size(); ++i) {
      primitive.data()[i] = 2.0 * rng.uniform01() - 1.0;
    }
    const Wrenches points = minkowski_wrenches(primitive, m);
    const MinkowskiSupport support(primitive, m);
    for (int trial = 0; trial < 200; ++trial) {
      Wrench u;
      for (int k = 0; k < 6; ++k) u[k] = 2.0 * rng.uniform01() - 1.0;
      u.normalize();
      Wrench point;
      std::int64_t id = -1;
      const double value = support.support(u, point, id);
      Eigen::Index best = 0;
      const double expected = (u.transpose() * points).maxCoeff(&best);
      EXPECT_NEAR(value, expected, 1e-14);
      ASSERT_GE(id, 0);
      ASSERT_LT(id, points.cols());
      EXPECT_LT((points.col(id) - point).norm(), 1e-14);  // the id names the point
      EXPECT_NEAR(u.dot(point), value, 1e-14);
    }
  }
}

TEST(MinkowskiSupportTest, PrimitiveIdsNameTheirMinkowskiColumns) {
  const int m = 3;
  Random rng(2);
  Wrenches primitive(6, 4 * m);
  for (Eigen::Index i = 0; i < primitive.size(); ++i) primitive.data()[i] = rng.uniform01();
  const Wrenches points = minkowski_wrenches(primitive, m);
  const MinkowskiSupport support(primitive, m);
  for (int column = 0; column < 4 * m; ++column) {
    const std::int64_t id = support.id_of_primitive(column);
    EXPECT_EQ(points.col(id), primitive.col(column)) << "column " << column;
  }
}

TEST(MinkowskiSupportTest, ADirectionAwayFromEveryEdgeSelectsTheOrigin) {
  const int m = 4;
  const Wrenches primitive = Wrenches::Ones(6, 4 * m);
  const MinkowskiSupport support(primitive, m);
  Wrench point;
  std::int64_t id = -1;
  EXPECT_EQ(support.support(-Wrench::Ones().normalized(), point, id), 0.0);
  EXPECT_EQ(id, 0);
  EXPECT_EQ(point, Wrench::Zero());
}

}  // namespace
}  // namespace graspga
