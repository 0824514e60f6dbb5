#include "core/quality/fast_grasp_evaluator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/search/random_search.h"
#include "core/search/search.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Both evaluators are exact to rounding: relative 1e-9 is the requirement, and near the
// force-closure boundary (epsilon ~1e-9) both are still exact to ~1e-17 absolute.
constexpr double kRelative = 1e-9;
constexpr double kAbsolute = 1e-15;
// Verdicts may differ only where the true epsilon is at the tolerance (1e-12); a mismatch
// with either epsilon above this is a failure.
constexpr double kBoundaryBand = 1e-10;

struct Agreement {
  int grasps = 0;
  int force_closure = 0;        // by the reference
  int boundary_mismatches = 0;  // verdicts differing inside the band
  double max_relative = 0.0;    // over force-closure grasps with epsilon >= 1e-6
};

/// Compares epsilon() and force_closure() of the fast evaluator with the reference epsilons.
Agreement compare(FastGraspEvaluator& fast, const std::vector<Grasp>& grasps,
                  const std::vector<double>& reference, const std::string& what) {
  Agreement a;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const Grasp& g = grasps[i];
    const double ref = reference[i];
    const double eps = fast.epsilon(g);
    const bool closure = fast.force_closure(g);
    ++a.grasps;
    a.force_closure += ref > 0.0;
    if ((ref > 0.0) != (eps > 0.0) || (eps > 0.0) != closure) {
      if (std::max(ref, eps) < kBoundaryBand) {
        ++a.boundary_mismatches;
        continue;
      }
      ADD_FAILURE() << what << " grasp " << i << " {" << g[0] << ", " << g[1] << ", " << g[2]
                    << ", " << g[3] << "}: reference " << ref << ", fast " << eps
                    << ", force_closure " << closure;
      continue;
    }
    if (ref > 0.0) {
      EXPECT_NEAR(eps, ref, kRelative * ref + kAbsolute) << what << " grasp " << i;
      if (ref >= 1e-6) a.max_relative = std::max(a.max_relative, std::abs(eps - ref) / ref);
    }
  }
  return a;
}

std::vector<double> reference_epsilons(QhullGraspEvaluator& reference,
                                       const std::vector<Grasp>& grasps) {
  std::vector<double> epsilons;
  epsilons.reserve(grasps.size());
  for (const Grasp& g : grasps) epsilons.push_back(reference.epsilon(g));
  return epsilons;
}

std::vector<Grasp> random_grasps(Eigen::Index num_points, int count, std::uint64_t seed,
                                 int fingers = kDefaultFingers) {
  Random rng(seed);
  std::vector<Grasp> grasps;
  for (int i = 0; i < count; ++i) grasps.push_back(random_distinct_grasp(fingers, num_points, rng));
  return grasps;
}

PointSet named_points(const std::string& name) {
  if (name == "sphere") return testing::sphere_points(1200, 11);
  if (name == "flat") return testing::ellipsoid_points(1200, 2.0, 1.0, 0.25, 12);
  return testing::ellipsoid_points(1200, 1.5, 1.0, 0.7, 13);
}

ContactModel model_with(int edges, QualityMetric metric = QualityMetric::kL1,
                        double half_angle = 10.0) {
  ContactModel model;
  model.cone_edges = edges;
  model.metric = metric;
  model.friction_half_angle_deg = half_angle;
  return model;
}

struct RandomCase {
  std::string object;
  int edges;
  int grasps;
  int fingers = kDefaultFingers;
  double half_angle = 10.0;
};

class RandomGraspAgreement : public ::testing::TestWithParam<RandomCase> {};

// 20,000 random grasps in all (16,000 with m = 4, 4,000 with m = 8): the Qhull reference
// dominates the time (0.4 ms and 3.4 ms a grasp).
INSTANTIATE_TEST_SUITE_P(
    L1, RandomGraspAgreement,
    ::testing::Values(RandomCase{"ellipsoid", 4, 6000}, RandomCase{"sphere", 4, 5000},
                      RandomCase{"flat", 4, 5000}, RandomCase{"ellipsoid", 8, 2000},
                      RandomCase{"sphere", 8, 1000}, RandomCase{"flat", 8, 1000}),
    [](const auto& info) { return info.param.object + "_m" + std::to_string(info.param.edges); });

// 3- and 5-finger hands: the same exactness (8,300 grasps; 3 fingers are force closure less
// often, so with a wider cone, 5 more).
INSTANTIATE_TEST_SUITE_P(Fingers, RandomGraspAgreement,
                         ::testing::Values(RandomCase{"ellipsoid", 4, 3000, 3, 20.0},
                                           RandomCase{"sphere", 8, 1500, 3, 20.0},
                                           RandomCase{"flat", 4, 3000, 3, 30.0},
                                           RandomCase{"ellipsoid", 4, 1500, 5},
                                           RandomCase{"sphere", 8, 800, 5},
                                           RandomCase{"flat", 4, 500, 5}),
                         [](const auto& info) {
                           return info.param.object + "_m" + std::to_string(info.param.edges) +
                                  "_d" + std::to_string(info.param.fingers);
                         });

TEST_P(RandomGraspAgreement, EpsilonAndVerdictEqualTheQhullReference) {
  const RandomCase& c = GetParam();
  const GraspProblem problem(named_points(c.object),
                             model_with(c.edges, QualityMetric::kL1, c.half_angle));
  QhullGraspEvaluator reference(problem);
  FastGraspEvaluator fast(problem);
  const auto grasps = random_grasps(problem.size(), c.grasps, 100 + c.edges, c.fingers);
  const Agreement a = compare(fast, grasps, reference_epsilons(reference, grasps), c.object);
  EXPECT_GT(a.force_closure, c.grasps / 100);
  EXPECT_LE(a.boundary_mismatches, c.grasps / 1000);
  EXPECT_LE(fast.counters().fallbacks, c.grasps / 1000);
  EXPECT_LE(a.max_relative, kRelative);
  RecordProperty("force_closure", a.force_closure);
  RecordProperty("fallbacks", static_cast<int>(fast.counters().fallbacks));
}

TEST(FastGraspEvaluatorTest, AgreesOnTheForceClosureGraspsOfGeneticAlgorithmRuns) {
  // A GA concentrates on good grasps, and its archive holds each one's reference epsilon.
  for (const int edges : {4, 8}) {
    const GraspProblem problem(named_points("ellipsoid"), model_with(edges));
    QhullGraspEvaluator reference(problem);
    FastGraspEvaluator fast(problem);
    SearchParameters parameters;
    parameters.population = edges == 4 ? 60 : 30;
    parameters.generations = edges == 4 ? 20 : 12;
    for (const std::uint64_t seed : {1u, 2u}) {
      Random rng(seed);
      const SearchResult result = run_search(reference, problem.size(), parameters, rng);
      const auto archived = result.archive.best(result.archive.size());
      ASSERT_GT(archived.size(), 10u) << "m = " << edges << ", seed " << seed;
      std::vector<Grasp> grasps;
      std::vector<double> epsilons;
      for (const ArchivedGrasp& a : archived) {
        grasps.push_back(a.indices);
        epsilons.push_back(a.epsilon);
      }
      const Agreement a = compare(fast, grasps, epsilons, "GA m=" + std::to_string(edges));
      EXPECT_EQ(a.force_closure, static_cast<int>(grasps.size()));
      EXPECT_EQ(a.boundary_mismatches, 0);
    }
    EXPECT_EQ(fast.counters().fallbacks, 0);
  }
}

/// Smallest friction half-angle (degrees) at which the grasp is force closure, by bisection.
double critical_half_angle(const PointSet& points, int edges, const Grasp& grasp) {
  double lo = 0.0;
  double hi = 10.0;
  for (int step = 0; step < 50; ++step) {
    const double mid = 0.5 * (lo + hi);
    const GraspProblem problem(points, model_with(edges, QualityMetric::kL1, mid));
    FastGraspEvaluator fast(problem);
    (fast.force_closure(grasp) ? hi : lo) = mid;
  }
  return hi;
}

TEST(FastGraspEvaluatorTest, AgreesNearTheForceClosureBoundary) {
  // Friction just above and below each grasp's critical angle: epsilon from ~1e-5 down to ~1e-9,
  // then 0.
  const PointSet points = testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 42);
  for (const int edges : {4, 8}) {
    const GraspProblem problem(points, model_with(edges));
    FastGraspEvaluator finder(problem);
    Random rng(7);
    int found = 0;
    int positive = 0;
    while (found < 8) {
      const Grasp g = random_distinct_grasp(kDefaultFingers, problem.size(), rng);
      if (!finder.force_closure(g)) continue;
      const GraspProblem frictionless(points, model_with(edges, QualityMetric::kL1, 0.5));
      if (FastGraspEvaluator(frictionless).force_closure(g)) continue;
      ++found;
      const double critical = critical_half_angle(points, edges, g);
      for (const double delta : {1e-3, 1e-5, 1e-7, -1e-7, -1e-5, -1e-3}) {
        const GraspProblem near(points, model_with(edges, QualityMetric::kL1, critical + delta));
        QhullGraspEvaluator reference(near);
        FastGraspEvaluator fast(near);
        const double ref = reference.epsilon(g);
        positive += ref > 0.0;
        const Agreement a =
            compare(fast, {g}, {ref}, "near boundary delta " + std::to_string(delta));
        EXPECT_EQ(a.boundary_mismatches, 0) << "delta " << delta << ", ref " << ref;
        EXPECT_EQ(fast.counters().fallbacks, 0);
        if (delta < -1e-6) {
          EXPECT_EQ(ref, 0.0) << "delta " << delta;
        }
      }
    }
    EXPECT_GE(positive, 3 * found);
  }
}

TEST(FastGraspEvaluatorTest, LinfAgreesOnAThousandGrasps) {
  // The L-infinity reference hull has (m+1)^4 = 256 points (50 ms a grasp): its epsilon is
  // checked on every force-closure grasp; force closure itself is the same for both metrics
  // (the Minkowski set holds the origin, so it is interior iff the primitive wrenches
  // positively span R^6), so the 1,000 random verdicts are checked against the L1 reference,
  // and that equivalence on a sample of the L-infinity reference.
  const int edges = 3;
  const PointSet points = testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 42);
  const GraspProblem l1(points, model_with(edges));
  const GraspProblem linf(points, model_with(edges, QualityMetric::kLinf));
  QhullGraspEvaluator reference_l1(l1), reference_linf(linf);
  FastGraspEvaluator fast_l1(l1), fast_linf(linf);
  // With 3 edges barely 1% of random grasps are force closure: add 60 that are.
  auto grasps = random_grasps(points.size(), 940, 31);
  Random rng(32);
  for (int found = 0; found < 60;) {
    const Grasp g = random_distinct_grasp(kDefaultFingers, points.size(), rng);
    if (fast_l1.force_closure(g)) {
      grasps.push_back(g);
      ++found;
    }
  }
  int closure = 0;
  int non_closure_checked = 0;
  double max_relative = 0.0;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const Grasp& g = grasps[i];
    const double eps = fast_linf.epsilon(g);
    const bool reference_closure = reference_l1.epsilon(g) > 0.0;
    ASSERT_EQ(eps > 0.0, reference_closure) << "grasp " << i;
    EXPECT_EQ(fast_linf.force_closure(g), reference_closure) << "grasp " << i;
    EXPECT_LE(fast_l1.epsilon(g), eps + 1e-13) << "L1 above Linf, grasp " << i;
    if (reference_closure) {
      ++closure;
      const double ref = reference_linf.epsilon(g);
      EXPECT_NEAR(eps, ref, kRelative * ref + kAbsolute) << "grasp " << i;
      max_relative = std::max(max_relative, std::abs(eps - ref) / ref);
    } else if (non_closure_checked < 20) {
      ++non_closure_checked;
      EXPECT_EQ(reference_linf.epsilon(g), 0.0) << "grasp " << i;
    }
  }
  EXPECT_GE(closure, 60);
  EXPECT_LE(max_relative, kRelative);
  EXPECT_EQ(fast_linf.counters().fallbacks, 0);
}

TEST(FastGraspEvaluatorTest, LinfAgreesForThreeAndFiveFingers) {
  // (m+1)^D reference points: 64 for D = 3, 1024 for D = 5 with m = 3. Force-closure grasps
  // only (found with the L1 fast test), so that every check compares two epsilons.
  const int edges = 3;
  const PointSet points = testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 43);
  const GraspProblem l1(points, model_with(edges, QualityMetric::kL1, 20.0));
  const GraspProblem linf(points, model_with(edges, QualityMetric::kLinf, 20.0));
  FastGraspEvaluator fast_l1(l1), fast_linf(linf);
  QhullGraspEvaluator reference_linf(linf);
  for (const int fingers : {3, 5}) {
    Random rng(static_cast<std::uint64_t>(50 + fingers));
    double max_relative = 0.0;
    for (int found = 0; found < (fingers == 3 ? 40 : 8);) {
      const Grasp g = random_distinct_grasp(fingers, points.size(), rng);
      if (!fast_l1.force_closure(g)) continue;
      ++found;
      const double eps = fast_linf.epsilon(g);
      const double ref = reference_linf.epsilon(g);
      ASSERT_GT(ref, 0.0) << fingers;
      EXPECT_NEAR(eps, ref, kRelative * ref + kAbsolute) << fingers;
      max_relative = std::max(max_relative, std::abs(eps - ref) / ref);
    }
    EXPECT_LE(max_relative, kRelative) << fingers;
  }
  EXPECT_EQ(fast_linf.counters().fallbacks, 0);
}

TEST(FastGraspEvaluatorTest, DegenerateGraspsGiveZeroAndNeverCrash) {
  const GraspProblem problem(named_points("ellipsoid"), model_with(8));
  FastGraspEvaluator fast(problem);
  QhullGraspEvaluator reference(problem);
  Random rng(4);
  int checked = 0;
  while (checked < 20) {
    const Grasp g = random_distinct_grasp(kDefaultFingers, problem.size(), rng);
    if (!fast.force_closure(g)) continue;
    ++checked;
    for (const Grasp& repeated : {Grasp{g[0], g[1], g[2], g[0]}, Grasp{g[0], g[1], g[0], g[1]},
                                  Grasp{g[3], g[3], g[3], g[3]}}) {
      EXPECT_EQ(fast.epsilon(repeated), 0.0);
      EXPECT_FALSE(fast.force_closure(repeated));
    }
  }
  EXPECT_EQ(fast.counters().fallbacks, 0);
}

TEST(FastGraspEvaluatorTest, FrictionlessContactsAreNeverForceClosure) {
  const GraspProblem problem(testing::sphere_points(200, 5),
                             model_with(4, QualityMetric::kL1, 0.0));
  FastGraspEvaluator fast(problem);
  for (const Grasp& g : random_grasps(problem.size(), 2000, 5)) {
    EXPECT_EQ(fast.epsilon(g), 0.0);
    EXPECT_FALSE(fast.force_closure(g));
  }
  EXPECT_EQ(fast.counters().fallbacks, 0);
}

TEST(FastGraspEvaluatorTest, CoplanarAndCoincidentContactsAgreeWithTheReference) {
  // Contacts on the rim of a disk (all in the plane z = 0, normals in it too), and a point set
  // where every point appears twice (distinct indices, identical contacts).
  PointSet rim;
  const int n = 240;
  rim.positions.resize(3, n);
  rim.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * i / n;
    rim.positions.col(i) = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
    rim.normals.col(i) = -rim.positions.col(i);
  }
  PointSet doubled = testing::ellipsoid_points(100, 1.5, 1.0, 0.7, 9);
  doubled.positions = doubled.positions.replicate(1, 2).eval();
  doubled.normals = doubled.normals.replicate(1, 2).eval();
  for (const PointSet* points : {&rim, &doubled}) {
    for (const int edges : {4, 8}) {
      const GraspProblem problem(*points, model_with(edges, QualityMetric::kL1, 20.0));
      QhullGraspEvaluator reference(problem);
      FastGraspEvaluator fast(problem);
      const auto grasps = random_grasps(problem.size(), edges == 4 ? 1500 : 300, 6);
      const Agreement a = compare(fast, grasps, reference_epsilons(reference, grasps),
                                  points == &rim ? "rim" : "doubled");
      EXPECT_LE(a.boundary_mismatches, 2);
      EXPECT_LE(fast.counters().fallbacks, 2);
    }
  }
}

TEST(FastGraspEvaluatorTest, NormalsOffUnitLengthAsValidationAllowsAgree) {
  // validate_point_set() accepts normals of length 1 +- 1e-6, and the edge wrenches scale with
  // it: the hemisphere test must still only reject what the reference rejects.
  PointSet points = testing::ellipsoid_points(1200, 1.5, 1.0, 0.7, 13);
  for (Eigen::Index i = 0; i < points.size(); ++i)
    points.normals.col(i) *= i % 2 ? 1.0 + 9e-7 : 1.0 - 9e-7;
  const GraspProblem problem(points, model_with(4));
  QhullGraspEvaluator reference(problem);
  FastGraspEvaluator fast(problem);
  const auto grasps = random_grasps(problem.size(), 2000, 15);
  const Agreement a = compare(fast, grasps, reference_epsilons(reference, grasps), "off-unit");
  EXPECT_GT(a.force_closure, 20);
  EXPECT_EQ(a.boundary_mismatches, 0);
  EXPECT_EQ(fast.counters().fallbacks, 0);
}

TEST(FastGraspEvaluatorTest, RejectsIndicesOutsideThePointSetLikeTheReference) {
  const GraspProblem problem(testing::sphere_points(300, 1), model_with(4));
  FastGraspEvaluator fast(problem);
  EXPECT_THAT(
      [&] {
        fast.epsilon({0, 1, 2, 300});
      },
      ThrowsMessage<std::out_of_range>(HasSubstr("grasp index 300 is outside the 300")));
  EXPECT_THAT(
      [&] {
        fast.force_closure({-1, 1, 2, 3});
      },
      ThrowsMessage<std::out_of_range>(HasSubstr("grasp index -1")));
}

TEST(FastGraspEvaluatorTest, EpsilonIsExactlyInvariantUnderPermutation) {
  const GraspProblem problem(named_points("ellipsoid"), model_with(8));
  FastGraspEvaluator fast(problem);
  Random rng(16);
  int checked = 0;
  while (checked < 30) {
    Grasp g = random_distinct_grasp(kDefaultFingers, problem.size(), rng);
    const double epsilon = fast.epsilon(g);
    if (epsilon == 0.0) continue;
    ++checked;
    std::sort(g.begin(), g.end());
    do {
      EXPECT_EQ(fast.epsilon(g), epsilon);  // bit for bit
    } while (std::next_permutation(g.begin(), g.end()));
  }
}

TEST(FastGraspEvaluatorTest, ClonesAreIndependentAndAgree) {
  const GraspProblem problem(named_points("ellipsoid"), model_with(8));
  FastGraspEvaluator fast(problem);
  const auto clone = fast.clone();
  auto* typed = dynamic_cast<FastGraspEvaluator*>(clone.get());
  ASSERT_NE(typed, nullptr);
  for (const Grasp& g : random_grasps(problem.size(), 500, 12)) {
    EXPECT_EQ(clone->epsilon(g), fast.epsilon(g));
  }
  EXPECT_EQ(fast.counters().evaluations, 500);
  EXPECT_EQ(typed->counters().evaluations, 500);
  fast.reset_counters();
  EXPECT_EQ(fast.counters().evaluations, 0);
  EXPECT_EQ(typed->counters().evaluations, 500);
}

// Big point sets compute each contact's edges when a grasp needs them instead of tabulating
// every point's: the same bits either way, for every finger count and metric, clones too.
TEST(FastGraspEvaluatorTest, EdgesOnDemandGiveTheTablesBits) {
  for (const int m : {4, 8}) {
    for (const QualityMetric metric : {QualityMetric::kL1, QualityMetric::kLinf}) {
      const GraspProblem problem(named_points("ellipsoid"), model_with(m, metric, 20.0));
      FastGraspEvaluator table(problem, FastGraspEvaluator::EdgeStorage::kTable);
      FastGraspEvaluator on_demand(problem, FastGraspEvaluator::EdgeStorage::kOnDemand);
      const auto clone = on_demand.clone();
      int closure = 0;
      for (int fingers = kMinFingers; fingers <= kMaxFingers; ++fingers) {
        for (const Grasp& g : random_grasps(
                 problem.size(), metric == QualityMetric::kL1 ? 600 : 150, 17 + fingers, fingers)) {
          const double expected = table.epsilon(g);
          ASSERT_EQ(on_demand.epsilon(g), expected) << "m " << m << " D " << fingers;
          ASSERT_EQ(clone->epsilon(g), expected);
          ASSERT_EQ(on_demand.force_closure(g), table.force_closure(g));
          closure += expected > 0.0;
        }
      }
      EXPECT_GT(closure, 30) << "m " << m;
    }
  }
}

TEST(FastGraspEvaluatorTest, CountersAddUp) {
  const GraspProblem problem(named_points("ellipsoid"), model_with(4));
  FastGraspEvaluator fast(problem);
  int closure = 0;
  for (const Grasp& g : random_grasps(problem.size(), 3000, 14)) closure += fast.epsilon(g) > 0;
  fast.epsilon({1, 2, 1, 3});
  const FastEvaluatorCounters& c = fast.counters();
  EXPECT_EQ(c.evaluations, 3001);
  EXPECT_EQ(c.repeated_index, 1);
  EXPECT_EQ(c.force_closure, closure);
  EXPECT_GT(c.cone_rejections, 1000);
  EXPECT_GT(c.wolfe_rejections, 100);
  EXPECT_EQ(c.fallbacks, 0);
  EXPECT_EQ(c.repeated_index + c.cone_rejections + c.wolfe_rejections + c.polytope_runs,
            c.evaluations);
  EXPECT_GE(c.polytope_runs, closure);
}

}  // namespace
}  // namespace graspga
