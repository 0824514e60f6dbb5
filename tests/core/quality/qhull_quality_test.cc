#include "core/quality/qhull_quality.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/random.h"
#include "known_hulls.h"

namespace graspga {
namespace {

using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

using testing::cross_polytope;

TEST(QhullQualityTest, CrossPolytopeDistanceIsOneOverSqrtSix) {
  QhullQuality hull;
  const HullQuality q = hull.evaluate(cross_polytope());
  EXPECT_TRUE(q.force_closure());
  EXPECT_NEAR(q.epsilon, 1.0 / std::sqrt(6.0), 1e-15);
  EXPECT_EQ(q.facets, 64);  // 2^6 simplicial facets
}

TEST(QhullQualityTest, HypercubeDistanceIsHalfTheSide) {
  Wrenches cube(6, 64);
  for (int corner = 0; corner < 64; ++corner)
    for (int axis = 0; axis < 6; ++axis) cube(axis, corner) = (corner >> axis) & 1 ? 0.5 : -0.25;
  QhullQuality hull;
  EXPECT_NEAR(hull.evaluate(cube).epsilon, 0.25, 1e-15);
}

TEST(QhullQualityTest, ShiftedOriginGivesTheNearestFacet) {
  // Moving the cross-polytope by s along the diagonal moves the nearest facet plane
  // sum(x) = 1 closer: distance (1 - 6 s) / sqrt(6).
  const double s = 0.05;
  Wrenches shifted = cross_polytope();
  shifted.colwise() += Eigen::Matrix<double, 6, 1>::Constant(s);
  QhullQuality hull;
  EXPECT_NEAR(hull.evaluate(shifted).epsilon, (1.0 - 6.0 * s) / std::sqrt(6.0), 1e-15);
}

TEST(QhullQualityTest, OriginOutsideOrOnTheBoundaryIsNotForceClosure) {
  QhullQuality hull;
  Wrenches outside = cross_polytope();
  outside.row(0).array() += 2.0;
  EXPECT_EQ(hull.evaluate(outside).epsilon, 0.0);
  Wrenches touching = cross_polytope();
  touching.row(0).array() += 1.0;  // origin is now the vertex -e_0 + e_0
  EXPECT_EQ(hull.evaluate(touching).epsilon, 0.0);
}

TEST(QhullQualityTest, DegenerateInputsAreNotForceClosureAndNeverCrash) {
  QhullQuality hull;
  EXPECT_TRUE(hull.evaluate(Wrenches(6, 0)).degenerate);
  EXPECT_TRUE(hull.evaluate(Wrenches::Identity(6, 6)).degenerate);  // too few points
  Wrenches flat = cross_polytope();
  flat.row(5).setZero();  // spans only 5 dimensions
  const HullQuality q = hull.evaluate(flat);
  EXPECT_TRUE(q.degenerate);
  EXPECT_EQ(q.epsilon, 0.0);
  Wrenches duplicate(6, 24);
  duplicate << cross_polytope(), cross_polytope();  // every point twice
  EXPECT_NEAR(hull.evaluate(duplicate).epsilon, 1.0 / std::sqrt(6.0), 1e-15);
  Wrenches same = Wrenches::Ones(6, 10);
  EXPECT_TRUE(hull.evaluate(same).degenerate);
  // The context is reusable after every failure.
  EXPECT_NEAR(hull.evaluate(cross_polytope()).epsilon, 1.0 / std::sqrt(6.0), 1e-15);
}

TEST(QhullQualityTest, EveryPointIsInsideEveryFacetOfARandomHull) {
  // The reported epsilon is the minimum over real facets: no input point may lie beyond
  // the half-space at distance epsilon along any direction it reports, so check the
  // definition directly: epsilon <= min over unit directions of the support function.
  Random rng(11);
  QhullQuality hull;
  for (int trial = 0; trial < 20; ++trial) {
    Wrenches w(6, 40);
    testing::fill_uniform(w, rng);
    const double epsilon = hull.evaluate(w).epsilon;
    ASSERT_GT(epsilon, 0.0);
    for (int d = 0; d < 2000; ++d) {
      Eigen::Matrix<double, 6, 1> u;
      for (int k = 0; k < 6; ++k) u[k] = 2.0 * rng.uniform01() - 1.0;
      u.normalize();
      EXPECT_GE((u.transpose() * w).maxCoeff(), epsilon - 1e-12);
    }
  }
}

}  // namespace
}  // namespace graspga
