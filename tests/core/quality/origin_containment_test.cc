#include "core/quality/origin_containment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/random.h"
#include "core/quality/qhull_quality.h"
#include "known_hulls.h"

namespace graspga {
namespace {

using testing::cross_polytope;

Simplex6 simplex_of(const Wrenches& points, const ContainmentResult& result) {
  Simplex6 s;
  for (int j = 0; j < 7; ++j) s.col(j) = points.col(result.simplex[static_cast<std::size_t>(j)]);
  return s;
}

Wrenches random_cloud(int count, double shift, Random& rng) {
  Wrenches w(6, count);
  testing::fill_uniform(w, rng);
  Wrench offset;
  for (int k = 0; k < 6; ++k) offset[k] = shift * (2.0 * rng.uniform01() - 1.0);
  w.colwise() += offset;
  return w;
}

TEST(OriginContainmentTest, ShiftedCrossPolytopeHoldsTheOriginInAReturnedSimplex) {
  OriginContainment test;
  Wrenches w = cross_polytope();
  w.colwise() += Wrench(0.05, -0.02, 0.03, 0.01, -0.04, 0.02);
  const ContainmentResult result = test.test(w);
  ASSERT_EQ(result.verdict, Containment::kInside);
  const SimplexFacets facets = simplex_facets(simplex_of(w, result));
  ASSERT_TRUE(facets.valid);
  EXPECT_GT(facets.offsets.minCoeff(), 0.0);
}

TEST(OriginContainmentTest, CrossPolytopeHasTheOriginOnASegment) {
  // The origin is the midpoint of +-e_0: the corral reaches it with two points, and the
  // simplex completed from them holds the origin on its boundary (ExpandingPolytope decides).
  OriginContainment test;
  const Wrenches w = cross_polytope();
  const ContainmentResult result = test.test(w);
  ASSERT_EQ(result.verdict, Containment::kNearSimplexBoundary);
  const SimplexFacets facets = simplex_facets(simplex_of(w, result));
  ASSERT_TRUE(facets.valid);
  EXPECT_NEAR(facets.offsets.minCoeff(), 0.0, 1e-15);
}

TEST(OriginContainmentTest, OriginOutsideOrAtAVertexIsNotInside) {
  OriginContainment test;
  Wrenches outside = cross_polytope();
  outside.row(0).array() += 2.0;
  EXPECT_EQ(test.test(outside).verdict, Containment::kOutside);
  Wrenches touching = cross_polytope();
  touching.row(0).array() += 1.0;  // the origin is the vertex -e_0 + e_0
  EXPECT_NE(test.test(touching).verdict, Containment::kInside);
}

TEST(OriginContainmentTest, DegenerateInputsAreOutsideAndNeverCrash) {
  OriginContainment test;
  EXPECT_EQ(test.test(Wrenches(6, 0)).verdict, Containment::kOutside);
  EXPECT_EQ(test.test(Wrenches::Identity(6, 6)).verdict, Containment::kOutside);
  EXPECT_EQ(test.test(Wrenches::Zero(6, 20)).verdict, Containment::kOutside);
  Wrenches flat = cross_polytope();
  flat.row(5).setZero();  // spans 5 dimensions; the origin is even one of the points
  EXPECT_EQ(test.test(flat).verdict, Containment::kOutside);
  Wrenches flat_off = cross_polytope();
  flat_off.row(5).setConstant(0.5);  // a hyperplane missing the origin
  EXPECT_EQ(test.test(flat_off).verdict, Containment::kOutside);
  Wrenches shifted = cross_polytope();
  shifted.colwise() += Wrench(0.05, -0.02, 0.03, 0.01, -0.04, 0.02);
  Wrenches duplicate(6, 24);
  duplicate << shifted, shifted;
  EXPECT_EQ(test.test(duplicate).verdict, Containment::kInside);
  Wrenches nan = shifted;
  nan(3, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(test.test(nan).verdict, Containment::kUndecided);
  EXPECT_EQ(test.test(shifted).verdict, Containment::kInside);  // still usable
}

TEST(OriginContainmentTest, AgreesWithQhullOnRandomClouds) {
  Random rng(21);
  OriginContainment test;
  QhullQuality hull;
  int inside = 0;
  int outside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Wrenches w = random_cloud(7 + trial % 30, 0.2 + 1.2 * rng.uniform01(), rng);
    const double epsilon = hull.evaluate(w).epsilon;
    const ContainmentResult result = test.test(w);
    ASSERT_NE(result.verdict, Containment::kUndecided) << "trial " << trial;
    if (result.verdict == Containment::kInside) {
      ++inside;
      EXPECT_GT(epsilon, 0.0) << "trial " << trial;
      EXPECT_TRUE(simplex_facets(simplex_of(w, result)).valid);
    } else if (result.verdict == Containment::kOutside) {
      ++outside;
      EXPECT_EQ(epsilon, 0.0) << "trial " << trial;
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 50);
}

TEST(OriginContainmentTest, FacetsFromItsFactorsEqualThoseOfTheSimplex) {
  Random rng(9);
  OriginContainment containment;
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Wrenches w(6, 16);
    testing::fill_uniform(w, rng);
    const ContainmentResult result = containment.test(w);
    SimplexFacets own;
    containment.facets(own);
    if (result.verdict != Containment::kInside &&
        result.verdict != Containment::kNearSimplexBoundary) {
      EXPECT_FALSE(own.valid) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(own.valid) << "trial " << trial;
    const SimplexFacets direct = simplex_facets(simplex_of(w, result));
    ASSERT_TRUE(direct.valid);
    EXPECT_LE((own.normals - direct.normals).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    EXPECT_LE((own.offsets - direct.offsets).cwiseAbs().maxCoeff(), 1e-13) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

TEST(SimplexFacetsTest, PlanesPassThroughTheirVerticesWithOutwardUnitNormals) {
  Random rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    Simplex6 s;
    testing::fill_uniform(s, rng);
    const SimplexFacets f = simplex_facets(s);
    ASSERT_TRUE(f.valid);
    for (int k = 0; k < 7; ++k) {
      EXPECT_NEAR(f.normals.col(k).norm(), 1.0, 1e-14);
      for (int j = 0; j < 7; ++j) {
        const double height = f.normals.col(k).dot(s.col(j)) - f.offsets(k);
        if (j == k) {
          EXPECT_LT(height, 0.0);
        } else {
          EXPECT_NEAR(height, 0.0, 1e-12);
        }
      }
    }
  }
}

TEST(SimplexFacetsTest, KnownOffsetsAndFlatSimplices) {
  // Vertices e_1..e_6 and -(1,...,1)/6 * 6 = -1: the facet x_1 + ... + x_6 = 1 is at 1/sqrt(6).
  Simplex6 s;
  s.leftCols<6>() = Eigen::Matrix<double, 6, 6>::Identity();
  s.col(6) = -Wrench::Ones();
  const SimplexFacets f = simplex_facets(s);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.offsets(6), 1.0 / std::sqrt(6.0), 1e-15);
  Simplex6 flat = s;
  flat.row(2).setZero();
  EXPECT_FALSE(simplex_facets(flat).valid);
  Simplex6 repeated = s;
  repeated.col(3) = repeated.col(4);
  EXPECT_FALSE(simplex_facets(repeated).valid);
}

TEST(SimplexFacetsTest, BarycentricMapIsTheInverseAndABadOneIsRefused) {
  Random rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    Simplex6 s;
    testing::fill_uniform(s, rng);
    const SimplexFacets f = simplex_facets(s);
    ASSERT_TRUE(f.valid);
    Eigen::Matrix<double, 7, 7> homogeneous;
    homogeneous.row(0).setOnes();
    homogeneous.bottomRows<6>() = s;
    EXPECT_LE((f.barycentric * homogeneous - Eigen::Matrix<double, 7, 7>::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-11);
    // Recomputed from its own map: the same planes to the last bit.
    SimplexFacets again;
    again.barycentric = f.barycentric;
    facets_from_barycentric(s, again);
    ASSERT_TRUE(again.valid);
    EXPECT_EQ(again.normals, f.normals);
    EXPECT_EQ(again.offsets, f.offsets);
    // A map that is off by 1e-6 puts planes 1e-6 off their vertices: refused.
    SimplexFacets off;
    off.barycentric = f.barycentric;
    off.barycentric(3, 2) += 1e-6;
    facets_from_barycentric(s, off);
    EXPECT_FALSE(off.valid);
    // A vanishing gradient is refused by the planes alone.
    SimplexFacets zero;
    zero.barycentric = f.barycentric;
    zero.barycentric.row(4).tail<6>().setZero();
    EXPECT_FALSE(facet_planes_from_barycentric(zero));
    EXPECT_FALSE(zero.valid);
  }
}

}  // namespace
}  // namespace graspga
