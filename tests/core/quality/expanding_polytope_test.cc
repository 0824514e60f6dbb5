#include "core/quality/expanding_polytope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/common/random.h"
#include "core/quality/grasp_evaluator.h"
#include "core/quality/qhull_quality.h"
#include "known_hulls.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using testing::cross_polytope;

/// The simplex OriginContainment found in `points`: its vertices and their column ids.
void take_simplex(const Wrenches& points, const ContainmentResult& found, Simplex6& simplex,
                  std::array<std::int64_t, 7>& ids) {
  for (int j = 0; j < 7; ++j) {
    ids[static_cast<std::size_t>(j)] = found.simplex[static_cast<std::size_t>(j)];
    simplex.col(j) = points.col(found.simplex[static_cast<std::size_t>(j)]);
  }
}

/// Distance by EPA from the simplex OriginContainment finds; -1 if it finds none.
PolytopeDistance epa_distance(const Wrenches& points) {
  OriginContainment containment;
  const ContainmentResult found = containment.test(points);
  PolytopeDistance none;
  none.distance = -1.0;
  if (found.verdict != Containment::kInside && found.verdict != Containment::kNearSimplexBoundary) {
    return none;
  }
  Simplex6 simplex;
  std::array<std::int64_t, 7> ids{};
  take_simplex(points, found, simplex, ids);
  ExpandingPolytope epa;
  return epa.distance(PointSetSupport(points), simplex, ids);
}

TEST(ExpandingPolytopeTest, CrossPolytopeDistanceIsOneOverSqrtSix) {
  const PolytopeDistance d = epa_distance(cross_polytope());
  ASSERT_TRUE(d.certified) << d.failure;
  EXPECT_NEAR(d.distance, 1.0 / std::sqrt(6.0), 1e-15);
  EXPECT_NEAR(d.normal.cwiseAbs().sum(), std::sqrt(6.0), 1e-14);  // a (+-1, ..., +-1) / sqrt 6
}

TEST(ExpandingPolytopeTest, HypercubeDistanceIsTheNearestSide) {
  Wrenches cube(6, 64);
  for (int corner = 0; corner < 64; ++corner)
    for (int axis = 0; axis < 6; ++axis) cube(axis, corner) = (corner >> axis) & 1 ? 0.5 : -0.25;
  const PolytopeDistance d = epa_distance(cube);
  ASSERT_TRUE(d.certified) << d.failure;
  EXPECT_NEAR(d.distance, 0.25, 1e-15);
}

TEST(ExpandingPolytopeTest, ShiftedCrossPolytopeGivesTheNearestFacet) {
  for (const double s : {0.01, 0.05, 0.1, 0.15}) {
    Wrenches shifted = cross_polytope();
    shifted.colwise() += Wrench::Constant(s);
    const PolytopeDistance d = epa_distance(shifted);
    ASSERT_TRUE(d.certified) << d.failure;
    EXPECT_NEAR(d.distance, (1.0 - 6.0 * s) / std::sqrt(6.0), 1e-15) << "shift " << s;
  }
}

TEST(ExpandingPolytopeTest, OriginOnTheBoundaryGivesZero) {
  // Points on both sides of x_0 = 0 except that none has x_0 < 0: the hyperplane x_0 = 0
  // supports the hull and holds the origin in its relative interior.
  Wrenches w = cross_polytope();
  w.col(6).setZero();  // -e_0 replaced by the origin...
  w.col(6)(1) = 1e-3;  // ...nudged off it so the point is not a duplicate of the face centre
  const PolytopeDistance d = epa_distance(w);
  if (d.distance >= 0.0) {  // the containment test may already call it outside
    ASSERT_TRUE(d.certified) << d.failure;
    EXPECT_NEAR(d.distance, 0.0, 1e-14);
  }
}

TEST(ExpandingPolytopeTest, EqualsQhullOnRandomClouds) {
  Random rng(17);
  QhullQuality hull;
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Wrenches w(6, 8 + trial % 40);
    testing::fill_uniform(w, rng);
    Wrench offset;
    for (int k = 0; k < 6; ++k) offset[k] = 0.3 * (2.0 * rng.uniform01() - 1.0);
    w.colwise() += offset;
    const double reference = hull.evaluate(w).epsilon;
    const PolytopeDistance d = epa_distance(w);
    if (reference == 0.0) {
      EXPECT_TRUE(d.distance < 0.0 || d.distance <= kForceClosureTolerance) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(d.certified) << "trial " << trial << ": " << d.failure;
    EXPECT_NEAR(d.distance, reference, 1e-12 * reference) << "trial " << trial;
    // The answer's plane is exact to rounding (a few ulps of the coordinates, ~1.5): no error
    // of the planes it was derived from reaches it.
    EXPECT_NEAR(d.distance, reference, 1e-15) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(ExpandingPolytopeTest, PolytopesOfMoreThan64VerticesLinkByWalkingAndStillEqualQhull) {
  // Up to 64 vertices the new facets are linked by 3-face keys (bit masks of vertex slots);
  // beyond, by walking around each 3-face. A round cloud makes EPA take far more vertices.
  Random rng(21);
  QhullQuality hull;
  for (int trial = 0; trial < 3; ++trial) {
    Wrenches w(6, 400);
    for (Eigen::Index j = 0; j < w.cols(); ++j) {
      for (int k = 0; k < 6; ++k) w(k, j) = 2.0 * rng.uniform01() - 1.0;
      w.col(j).normalize();
    }
    const PolytopeDistance d = epa_distance(w);
    ASSERT_TRUE(d.certified) << "trial " << trial << ": " << d.failure;
    EXPECT_GT(7 + d.expansions, 64) << "trial " << trial;
    const double reference = hull.evaluate(w).epsilon;
    EXPECT_NEAR(d.distance, reference, 1e-12 * reference) << "trial " << trial;
  }
}

TEST(ExpandingPolytopeTest, AnswerPlanesOfGraspWrenchesAreExactToRounding) {
  // On a grasp's wrenches the facets' planes come through chains of pencils and pivots; the
  // answer's own plane must still hold its wrenches to rounding: the support value along the
  // returned normal equals the returned distance within 3e-16 of the wrench scale.
  ContactModel model;
  model.cone_edges = 4;
  const GraspProblem problem(testing::ellipsoid_points(1200, 0.06, 0.04, 0.03, 5), model);
  Random rng(6);
  OriginContainment containment;
  ExpandingPolytope epa;
  int closure = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 40000; ++trial) {
    Grasp grasp{};
    for (auto& index : grasp) index = static_cast<int>(rng.uniform01() * 1200.0);
    const Wrenches w = problem.wrenches(grasp);
    const ContainmentResult found = containment.test(w);
    if (found.verdict != Containment::kInside) continue;
    Simplex6 simplex;
    std::array<std::int64_t, 7> ids{};
    take_simplex(w, found, simplex, ids);
    const PolytopeDistance d = epa.distance(PointSetSupport(w), simplex, ids);
    ASSERT_TRUE(d.certified) << "trial " << trial << ": " << d.failure;
    const double scale = w.colwise().norm().maxCoeff();
    worst = std::max(worst, std::abs((d.normal.transpose() * w).maxCoeff() - d.distance) / scale);
    ++closure;
  }
  EXPECT_GT(closure, 500);
  EXPECT_LE(worst, 3e-16);
}

TEST(ExpandingPolytopeTest, InnerPolytopeIsConvexAndItsNearestFacetIsTheAnswer) {
  Random rng(3);
  ExpandingPolytope epa;
  int pivots = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Wrenches w(6, 40);
    testing::fill_uniform(w, rng);
    OriginContainment containment;
    const ContainmentResult found = containment.test(w);
    ASSERT_EQ(found.verdict, Containment::kInside);
    Simplex6 simplex;
    std::array<std::int64_t, 7> ids{};
    take_simplex(w, found, simplex, ids);
    const PolytopeDistance d = epa.distance(PointSetSupport(w), simplex, ids);
    ASSERT_TRUE(d.certified) << d.failure;
    EXPECT_LE(d.pivots, ExpandingPolytope::kMaxPivots);
    pivots += d.pivots;
    Wrenches normals, vertices;
    Eigen::VectorXd offsets;
    epa.inner_polytope(normals, offsets, vertices);
    EXPECT_EQ(vertices.cols(), 7 + d.expansions);
    EXPECT_NEAR(offsets.minCoeff(), d.distance, 1e-15);
    // Every vertex is beneath every facet: the inner polytope is convex.
    const Eigen::MatrixXd heights = (normals.transpose() * vertices).colwise() - offsets;
    EXPECT_LE(heights.maxCoeff(), 1e-12);
    // And the nearest facet supports the whole point set.
    EXPECT_LE((d.normal.transpose() * w).maxCoeff(), d.distance + 1e-12);
  }
  EXPECT_GT(pivots, 0);  // the simplex pivots ran, and the answers above stand with them
}

TEST(ExpandingPolytopeTest, RefusesStartsItCannotUse) {
  const Wrenches w = cross_polytope();
  ExpandingPolytope epa;
  Simplex6 outside;
  for (int j = 0; j < 7; ++j) outside.col(j) = w.col(j % 6) + 3.0 * Wrench::Ones();
  outside.col(6) = Wrench::Constant(4.0);
  const std::array<std::int64_t, 7> ids{0, 1, 2, 3, 4, 5, 6};
  const PolytopeDistance a = epa.distance(PointSetSupport(w), outside, ids);
  EXPECT_FALSE(a.certified);
  EXPECT_EQ(std::string(a.failure), "origin not in the starting simplex");
  Simplex6 flat = Simplex6::Zero();
  flat.topRows<5>().setRandom();
  const PolytopeDistance b = epa.distance(PointSetSupport(w), flat, ids);
  EXPECT_FALSE(b.certified);
  EXPECT_EQ(std::string(b.failure), "flat starting simplex");
}

}  // namespace
}  // namespace graspga
