#include "core/search/exhaustive_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "core/common/random.h"
#include "core/quality/fast_grasp_evaluator.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::ThrowsMessage;

GraspProblem problem_of(PointSet points, QualityMetric metric = QualityMetric::kL1, int m = 4,
                        double half_angle_deg = 10.0) {
  ContactModel model;
  model.cone_edges = m;
  model.metric = metric;
  model.friction_half_angle_deg = half_angle_deg;
  return GraspProblem(std::move(points), model);
}

// Every grasp by brute force with the reference evaluator, in the plainest loops.
struct BruteForce {
  std::int64_t grasps = 0;
  std::vector<ArchivedGrasp> force_closure;  // best first
};

BruteForce brute_force(const GraspProblem& problem, int d) {
  QhullGraspEvaluator qhull(problem);
  BruteForce out;
  const auto n = static_cast<int>(problem.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int e = b + 1; e < n; ++e) {
        if (d == 3) {
          ++out.grasps;
          const Grasp t{a, b, e};
          if (const double eps = qhull.epsilon(t); eps > 0) out.force_closure.push_back({t, eps});
          continue;
        }
        for (int f = e + 1; f < n; ++f) {
          ++out.grasps;
          const Grasp t{a, b, e, f};
          if (const double eps = qhull.epsilon(t); eps > 0) out.force_closure.push_back({t, eps});
        }
      }
  std::sort(out.force_closure.begin(), out.force_closure.end(),
            [](const ArchivedGrasp& x, const ArchivedGrasp& y) {
              return x.epsilon != y.epsilon ? x.epsilon > y.epsilon : x.indices < y.indices;
            });
  return out;
}

TEST(ExhaustiveSearchTest, Binomials) {
  EXPECT_EQ(binomial(400, 4), 1050739900);
  EXPECT_EQ(binomial(60, 4), 487635);
  EXPECT_EQ(binomial(5, 5), 1);
  EXPECT_EQ(binomial(3, 4), 0);
  EXPECT_EQ(binomial(10000, 5), 832500291625002000);
  EXPECT_EQ(binomial(100000, 5), -1);  // past 2^62
}

TEST(ExhaustiveSearchTest, QuantilesInterpolateLikeNumpy) {
  const std::vector<double> v{1.0, 2.0, 4.0, 8.0};
  EXPECT_EQ(quantile(v, 0.0), 1.0);
  EXPECT_EQ(quantile(v, 1.0), 8.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.9), 6.8);
  EXPECT_THAT([&] { quantile({}, 0.5); },
              ThrowsMessage<std::invalid_argument>("quantile of no values"));
  EXPECT_THAT([&] { quantile(v, 1.5); },
              ThrowsMessage<std::invalid_argument>("quantile p = 1.500000 is outside [0, 1]"));
}

TEST(ExhaustiveSearchTest, MatchesBruteForceWithTheReference) {
  for (const int d : {3, 4}) {
    // 3 fingers need more friction than 10 degrees to hold anything.
    const GraspProblem problem = problem_of(testing::ellipsoid_points(20, 0.06, 0.04, 0.03, 3),
                                            QualityMetric::kL1, 4, d == 3 ? 30.0 : 10.0);
    const BruteForce want = brute_force(problem, d);
    ExhaustiveParameters parameters;
    parameters.fingers = d;
    parameters.top_k = 10;
    const ExhaustiveResult got = exhaustive_search(problem, parameters);
    EXPECT_EQ(got.grasps, want.grasps) << d;
    ASSERT_EQ(got.force_closure, static_cast<std::int64_t>(want.force_closure.size())) << d;
    ASSERT_GT(got.force_closure, 10);
    ASSERT_EQ(got.best.size(), 10u);
    for (std::size_t r = 0; r < got.best.size(); ++r) {
      EXPECT_EQ(got.best[r].indices, want.force_closure[r].indices) << d << " rank " << r;
      EXPECT_NEAR(got.best[r].epsilon, want.force_closure[r].epsilon, 1e-13) << d;
    }
    std::vector<double> all;
    for (const auto& g : want.force_closure) all.push_back(g.epsilon);
    std::sort(all.begin(), all.end());
    ASSERT_EQ(got.epsilons.size(), all.size());
    for (std::size_t i = 0; i < all.size(); ++i) EXPECT_NEAR(got.epsilons[i], all[i], 1e-13);
  }
}

TEST(ExhaustiveSearchTest, ThreadsAndPruningChangeNothingButTheWork) {
  const GraspProblem problem = problem_of(testing::sphere_points(40, 11));
  ExhaustiveParameters one;
  one.top_k = 25;
  const ExhaustiveResult reference = exhaustive_search(problem, one);
  ASSERT_EQ(reference.evaluated, reference.force_closure);
  for (const int threads : {2, 3}) {
    for (const bool distribution : {true, false}) {
      ExhaustiveParameters p = one;
      p.threads = threads;
      p.distribution = distribution;
      std::int64_t last_done = -1, calls = 0;
      const ExhaustiveResult got =
          exhaustive_search(problem, p, [&](std::int64_t done, std::int64_t total) {
            EXPECT_GE(done, last_done);
            EXPECT_EQ(total, binomial(40, 4));
            last_done = done;
            ++calls;
          });
      EXPECT_EQ(last_done, binomial(40, 4));
      EXPECT_GE(calls, 1);
      EXPECT_EQ(got.force_closure, reference.force_closure);
      ASSERT_EQ(got.best.size(), reference.best.size());
      for (std::size_t r = 0; r < got.best.size(); ++r) {
        EXPECT_EQ(got.best[r].indices, reference.best[r].indices) << threads << " " << r;
        EXPECT_EQ(got.best[r].epsilon, reference.best[r].epsilon);
      }
      if (distribution) {
        EXPECT_EQ(got.epsilons, reference.epsilons);
        EXPECT_EQ(got.pruned, 0);
      } else {
        EXPECT_TRUE(got.epsilons.empty());
        EXPECT_GT(got.pruned, 0) << "the bound pruned nothing";
        EXPECT_EQ(got.pruned + got.evaluated, got.force_closure);
      }
    }
  }
}

// Property: the bound is above the exact epsilon of every grasp, for both metrics, on random
// objects and grasps (seeded). The fast evaluator is exact to 1e-13 (fast_grasp_evaluator_test);
// Qhull on the L-infinity set's (m+1)^4 points would take seconds a grasp.
TEST(ExhaustiveSearchTest, TheBoundIsNeverBelowEpsilon) {
  for (const QualityMetric metric : {QualityMetric::kL1, QualityMetric::kLinf}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const GraspProblem problem =
          problem_of(testing::ellipsoid_points(60, 0.06, 0.04, 0.03, seed), metric, 6);
      const EpsilonBound bound(problem);
      FastGraspEvaluator exact(problem);
      Random rng(seed);
      int force_closure = 0;
      for (int trial = 0; trial < 2000; ++trial) {
        std::set<int> picked;
        while (picked.size() < 4) picked.insert(static_cast<int>(rng.uniform_index(60)));
        auto it = picked.begin();
        const Grasp g{*it, *std::next(it), *std::next(it, 2), *std::next(it, 3)};
        const double eps = exact.epsilon(g);
        force_closure += eps > 0;
        EXPECT_GE(bound(g) + 1e-13, eps) << to_string(metric) << " seed " << seed;
      }
      EXPECT_GT(force_closure, 0);
    }
  }
}

TEST(ExhaustiveSearchTest, RefusesWhatItCannotDo) {
  const GraspProblem problem = problem_of(testing::sphere_points(6, 1));
  ExhaustiveParameters p;
  p.fingers = 6;
  EXPECT_THAT([&] { exhaustive_search(problem, p); },
              ThrowsMessage<std::invalid_argument>("fingers = 6 is outside [3, 5]"));
  const GraspProblem small = problem_of(testing::sphere_points(4, 1));
  p.fingers = 5;
  EXPECT_THAT(
      [&] { exhaustive_search(small, p); },
      ThrowsMessage<std::invalid_argument>("a 5-finger grasp needs 5 points; the object has 4"));
  p.fingers = 4;
  p.threads = 0;
  EXPECT_THAT([&] { exhaustive_search(problem, p); },
              ThrowsMessage<std::invalid_argument>("threads must be at least 1"));
  p.threads = 1;
  p.top_k = 0;
  EXPECT_THAT([&] { exhaustive_search(problem, p); },
              ThrowsMessage<std::invalid_argument>("top_k must be at least 1"));
}

}  // namespace
}  // namespace graspga
