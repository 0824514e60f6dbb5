#include "core/search/certify_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "core/common/random.h"
#include "core/quality/fast_grasp_evaluator.h"
#include "core/search/exhaustive_search.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::ThrowsMessage;

GraspProblem problem_of(PointSet points, QualityMetric metric, int m, double half_angle_deg) {
  ContactModel model;
  model.cone_edges = m;
  model.metric = metric;
  model.friction_half_angle_deg = half_angle_deg;
  return GraspProblem(std::move(points), model);
}

// The reference: every D-subset that keeps the constraints, by the fast evaluator, best first
// (larger epsilon, then smaller indices), as the exhaustive pass orders them.
ArchivedGrasp constrained_optimum(const GraspProblem& problem, int d,
                                  const HandConstraints& constraints) {
  FastGraspEvaluator fast(problem);
  ArchivedGrasp best{Grasp::zeros(d), 0.0};
  bool any = false;
  const auto n = static_cast<int>(problem.size());
  Grasp grasp = Grasp::zeros(d);
  std::vector<int> index(static_cast<std::size_t>(d));
  for (int k = 0; k < d; ++k) index[k] = k;
  while (true) {
    for (int k = 0; k < d; ++k) grasp[k] = index[k];
    if (constraint_violation(constraints, problem.points(), grasp).empty() &&
        fast.force_closure(grasp)) {
      const double epsilon = fast.epsilon(grasp);
      if (!any || epsilon > best.epsilon || (epsilon == best.epsilon && grasp < best.indices)) {
        best = {grasp, epsilon};
        any = true;
      }
    }
    int k = d - 1;
    while (k >= 0 && index[k] == n - d + k) --k;
    if (k < 0) break;
    ++index[k];
    for (int j = k + 1; j < d; ++j) index[j] = index[j - 1] + 1;
  }
  return any ? best : ArchivedGrasp{Grasp(), 0.0};
}

TEST(CertifySearchTest, EqualsTheExhaustiveOptimumOn100RandomSetsWithConstraints) {
  Random rng(2026);
  int with_a_grasp = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int d = 3 + static_cast<int>(rng.uniform_index(3));
    const int n = (d == 5 ? 13 : 16) + static_cast<int>(rng.uniform_index(6));
    const QualityMetric metric = rng.flip(0.5) ? QualityMetric::kL1 : QualityMetric::kLinf;
    const int m = rng.flip(0.5) ? 4 : 8;
    const GraspProblem problem = problem_of(
        testing::ellipsoid_points(n, 0.05 + 0.03 * rng.uniform01(), 0.04, 0.03, 100 + trial),
        metric, m, d == 3 ? 30.0 : 15.0);
    HandConstraints constraints;
    if (rng.flip(0.5)) constraints.max_span = 0.06 + 0.06 * rng.uniform01();
    if (rng.flip(0.3)) constraints.min_separation = 0.01 * rng.uniform01();
    if (rng.flip(0.3)) constraints.excluded_halfspaces.push_back({{0, 0, 1}, 0.02});
    const ArchivedGrasp want = constrained_optimum(problem, d, constraints);
    CertifyParameters parameters;
    parameters.fingers = d;
    parameters.constraints = constraints;
    parameters.threads = 1 + trial % 2;
    parameters.directions = trial % 3 == 0 ? 64 : 256;
    const CertifyReport got = certify_search(problem, parameters);
    ASSERT_TRUE(got.certified) << trial;
    EXPECT_EQ(got.best.epsilon, want.epsilon)
        << trial << ": " << constraint_violation(constraints, problem.points(), got.best.indices)
        << " d " << d << " n " << n << " got size " << got.best.indices.size();
    if (want.epsilon > 0.0) {
      ++with_a_grasp;
      EXPECT_EQ(got.best.indices, want.indices) << trial;
      EXPECT_EQ(got.upper_bound, got.best.epsilon) << trial;
    }
    EXPECT_EQ(got.closed_share, 1.0) << trial;
    EXPECT_LE(got.evaluated, got.candidates);
    EXPECT_LE(got.candidates, got.grasps);
  }
  EXPECT_GT(with_a_grasp, 60);  // the sets are not all without force closure
}

TEST(CertifySearchTest, ThreadsDirectionsAndTheStartThresholdChangeOnlyTheWork) {
  const GraspProblem problem = problem_of(testing::sphere_points(36, 5), QualityMetric::kL1, 4, 10);
  ExhaustiveParameters exhaustive;
  exhaustive.top_k = 1;
  const ArchivedGrasp optimum = exhaustive_search(problem, exhaustive).best[0];
  CertifyParameters one;
  const CertifyReport reference = certify_search(problem, one);
  EXPECT_EQ(reference.best.indices, optimum.indices);
  EXPECT_EQ(reference.best.epsilon, optimum.epsilon);
  EXPECT_LT(reference.candidates, reference.grasps / 10);  // it prunes
  for (const double start : {0.0, 0.5 * optimum.epsilon, optimum.epsilon}) {
    for (const int threads : {1, 2, 3}) {
      CertifyParameters p = one;
      p.threads = threads;
      p.start_threshold = start;
      p.directions = threads == 3 ? 512 : 128;
      const CertifyReport got = certify_search(problem, p);
      EXPECT_EQ(got.best.indices, optimum.indices) << start << " " << threads;
      EXPECT_EQ(got.best.epsilon, optimum.epsilon);
      EXPECT_TRUE(got.certified);
    }
  }
}

TEST(CertifySearchTest, TheSupportBoundIsNeverBelowEpsilon) {
  for (const QualityMetric metric : {QualityMetric::kL1, QualityMetric::kLinf}) {
    for (const int m : {4, 8}) {
      const GraspProblem problem =
          problem_of(testing::ellipsoid_points(60, 0.06, 0.04, 0.03, 9), metric, m, 20.0);
      const Eigen::MatrixXd directions = certify_directions(256, 3);
      const Eigen::MatrixXd h = point_supports(problem, directions);
      FastGraspEvaluator fast(problem);
      Random rng(17);
      int closed = 0;
      for (int trial = 0; trial < 5000; ++trial) {
        const int d = 3 + static_cast<int>(rng.uniform_index(3));
        const Grasp grasp = random_distinct_grasp(d, problem.size(), rng);
        if (!fast.force_closure(grasp)) continue;
        ++closed;
        const double epsilon = fast.epsilon(grasp);
        double bound = std::numeric_limits<double>::infinity();
        for (Eigen::Index u = 0; u < directions.cols(); ++u) {
          double support = metric == QualityMetric::kL1 ? -1e300 : 0.0;
          for (const auto p : grasp)
            support = metric == QualityMetric::kL1 ? std::max(support, h(u, p))
                                                   : support + std::max(0.0, h(u, p));
          bound = std::min(bound, support);
        }
        ASSERT_GE(bound, epsilon - 1e-12) << trial;
      }
      EXPECT_GT(closed, 300);
    }
  }
}

TEST(CertifySearchTest, DirectionsAreTheAxesThenUnitVectors) {
  const Eigen::MatrixXd u = certify_directions(64, 1);
  EXPECT_EQ(u.col(0), (Eigen::Matrix<double, 6, 1>() << 1, 0, 0, 0, 0, 0).finished());
  EXPECT_EQ(u.col(11), (Eigen::Matrix<double, 6, 1>() << 0, 0, 0, 0, 0, -1).finished());
  for (int k = 0; k < 64; ++k) EXPECT_NEAR(u.col(k).norm(), 1.0, 1e-12);
  EXPECT_EQ(certify_directions(64, 1), u);
  EXPECT_NE(certify_directions(64, 2), u);
}

TEST(CertifySearchTest, StoppedItReportsTheBestAndABoundOnTheRest) {
  const GraspProblem problem = problem_of(testing::sphere_points(60, 8), QualityMetric::kL1, 4, 10);
  ExhaustiveParameters exhaustive;
  exhaustive.top_k = 1;
  exhaustive.threads = 2;
  const double optimum = exhaustive_search(problem, exhaustive).best[0].epsilon;
  CertifyParameters parameters;
  int calls = 0;
  const CertifyReport got = certify_search(problem, parameters, [&](const CertifyReport& r) {
    ++calls;
    EXPECT_GE(r.upper_bound + 1e-12, std::min(optimum, r.upper_bound));
    return false;  // stop at the first report
  });
  EXPECT_GE(calls, 1);
  if (!got.certified) {
    EXPECT_LT(got.closed_share, 1.0);
    EXPECT_GE(got.upper_bound, optimum - 1e-12);  // the optimum may be among what is left
  }
  EXPECT_LE(got.best.epsilon, optimum);
}

TEST(CertifySearchTest, BadParametersAreNamed) {
  const GraspProblem problem = problem_of(testing::sphere_points(10, 1), QualityMetric::kL1, 4, 10);
  CertifyParameters p;
  p.fingers = 6;
  EXPECT_THAT([&] { certify_search(problem, p); },
              ThrowsMessage<std::invalid_argument>("fingers = 6 is outside [3, 5]"));
  p = {};
  p.directions = 100;
  EXPECT_THAT(
      [&] { certify_search(problem, p); },
      ThrowsMessage<std::invalid_argument>("directions = 100 is not a positive multiple of 64"));
  p = {};
  p.constraints.excluded_halfspaces.push_back({{0, 0, 1}, -10.0});  // excludes everything
  EXPECT_THAT([&] { certify_search(problem, p); },
              ThrowsMessage<std::invalid_argument>(
                  "the hand constraints leave 0 of 10 points; a 4-finger grasp needs at least 4"));
}

}  // namespace
}  // namespace graspga
