#include "core/quality/grasp_measures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/random.h"
#include "core/quality/fast_grasp_evaluator.h"
#include "known_hulls.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

Wrenches hypercube(double lo, double hi) {
  Wrenches cube(6, 64);
  for (int corner = 0; corner < 64; ++corner)
    for (int axis = 0; axis < 6; ++axis) cube(axis, corner) = (corner >> axis) & 1 ? hi : lo;
  return cube;
}

TEST(HullVolumeTest, KnownPolytopes) {
  QhullQuality hull;
  // The cross-polytope conv(+-e_i) has volume 2^6 / 6!.
  EXPECT_NEAR(hull.volume(testing::cross_polytope()), 64.0 / 720.0, 1e-14);
  EXPECT_NEAR(hull.volume(hypercube(-0.5, 1.5)), 64.0, 64.0 * 1e-13);
  // With the origin outside, the facets it sees count negative: still the volume.
  EXPECT_NEAR(hull.volume(hypercube(2.0, 3.0)), 1.0, 1e-12);
  EXPECT_NEAR(hull.qhull_volume(hypercube(2.0, 3.0)), 1.0, 1e-12);
}

TEST(HullVolumeTest, DegenerateSetsHaveNoVolume) {
  QhullQuality hull;
  EXPECT_EQ(hull.volume(Wrenches::Identity(6, 6)), 0.0);  // 6 points
  Wrenches flat = hypercube(-1.0, 1.0);
  flat.row(5).setZero();  // all in the hyperplane x6 = 0
  EXPECT_EQ(hull.volume(flat), 0.0);
}

TEST(HullVolumeTest, AgreesWithQhullsOwnVolumeOnRandomSetsAndGrasps) {
  // Property: the determinant sum over the triangulated hull equals Qhull's qh_getarea total.
  QhullQuality hull;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Random rng(seed);
    const int count = 7 + static_cast<int>(rng.uniform_index(60));
    Wrenches points(6, count);
    for (int c = 0; c < count; ++c)
      for (int r = 0; r < 6; ++r) points(r, c) = rng.uniform01() * 2.0 - 0.3;
    const double qhull = hull.qhull_volume(points);
    EXPECT_NEAR(hull.volume(points), qhull, 1e-9 * qhull) << "seed " << seed;
  }
  for (const auto metric : {QualityMetric::kL1, QualityMetric::kLinf}) {
    ContactModel model;
    model.metric = metric;
    model.cone_edges = 4;
    const GraspProblem problem(testing::ellipsoid_points(200, 1.5, 1.0, 0.7, 3), model);
    FastGraspEvaluator evaluator(problem);
    Random rng(7);
    int checked = 0;
    while (checked < (metric == QualityMetric::kL1 ? 20 : 3)) {  // L-infinity: 625-point hulls
      Grasp grasp{static_cast<std::int32_t>(rng.uniform_index(200)),
                  static_cast<std::int32_t>(rng.uniform_index(200)),
                  static_cast<std::int32_t>(rng.uniform_index(200)),
                  static_cast<std::int32_t>(rng.uniform_index(200))};
      if (evaluator.epsilon(grasp) <= 0.0) continue;
      ++checked;
      const auto primitive = problem.wrenches(grasp);
      const Wrenches set = metric == QualityMetric::kL1
                               ? primitive
                               : minkowski_wrenches(primitive, model.cone_edges);
      const double volume = wrench_space_volume(problem, grasp, hull);
      EXPECT_GT(volume, 0.0);
      EXPECT_NEAR(volume, hull.qhull_volume(set), 1e-9 * volume) << to_string(metric);
    }
  }
}

TEST(RobustEpsilonTest, NearbyPointsAreExactlyThoseWithinTheRadius) {
  const GraspProblem problem(testing::ellipsoid_points(500, 1.5, 1.0, 0.7, 5), ContactModel{});
  const auto& p = problem.points().positions;
  for (const double radius : {0.05, 0.2, 0.7, 10.0}) {
    RobustEpsilon robust(problem, radius, EvaluatorKind::kFast);
    for (std::int32_t i = 0; i < 500; i += 37) {
      std::vector<std::int32_t> brute;
      for (std::int32_t j = 0; j < 500; ++j)
        if ((p.col(j) - p.col(i)).norm() <= radius) brute.push_back(j);
      EXPECT_EQ(robust.nearby(i), brute) << "radius " << radius << " point " << i;
    }
  }
}

TEST(RobustEpsilonTest, ARadiusBelowThePointSpacingGivesTheNominalEpsilon) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 9), ContactModel{});
  FastGraspEvaluator evaluator(problem);
  RobustEpsilon robust(problem, 1e-9, EvaluatorKind::kFast);
  Random rng(1);
  const Grasp grasp{3, 77, 150, 222};
  const auto [mean, p10] = robust.evaluate(grasp, 10, rng);
  EXPECT_EQ(mean, evaluator.epsilon(grasp));
  EXPECT_EQ(p10, evaluator.epsilon(grasp));
}

TEST(RobustEpsilonTest, MeanAndNearestRankPercentileOfTheSamples) {
  // Recomputed from the same seeded draws: the mean, and the ceil(0.1 K)-th smallest.
  const GraspProblem problem(testing::ellipsoid_points(400, 1.5, 1.0, 0.7, 4), ContactModel{});
  FastGraspEvaluator evaluator(problem);
  const Grasp grasp{10, 120, 250, 390};
  for (const int samples : {1, 9, 10, 11, 37}) {
    RobustEpsilon robust(problem, 0.3, EvaluatorKind::kFast);
    Random rng(5);
    const auto [mean, p10] = robust.evaluate(grasp, samples, rng);
    RobustEpsilon again(problem, 0.3, EvaluatorKind::kFast);
    Random replay(5);
    std::vector<double> epsilons;
    for (int s = 0; s < samples; ++s) {
      Grasp moved = grasp;
      for (auto& index : moved) {
        const auto& near = again.nearby(index);
        index = near[replay.uniform_index(near.size())];
      }
      epsilons.push_back(moved.repeats_an_index() ? 0.0 : evaluator.epsilon(moved));
    }
    double sum = 0.0;
    for (double e : epsilons) sum += e;
    std::sort(epsilons.begin(), epsilons.end());
    EXPECT_DOUBLE_EQ(mean, sum / samples) << samples;
    const auto rank = static_cast<std::size_t>(std::ceil(0.1 * samples));
    EXPECT_EQ(p10, epsilons[rank - 1]) << samples;
    EXPECT_LE(p10, mean);
  }
}

TEST(GraspMeasuresTest, ParametersAreChecked) {
  MeasureParameters p;
  EXPECT_NO_THROW(validate_measure_parameters(p, ContactModel{}, kDefaultFingers));
  p.robust_samples = 10;
  EXPECT_THAT([&] { validate_measure_parameters(p, ContactModel{}, kDefaultFingers); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("robust_radius: must be > 0 when robust_samples is set")));
  p.robust_samples = 0;
  p.sort_by = GraspSortKey::kRobustP10;
  EXPECT_THAT([&] { validate_measure_parameters(p, ContactModel{}, kDefaultFingers); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("sort_by: robust_p10 needs robust_samples > 0")));
  EXPECT_THAT([] { parse_grasp_sort_key("quality"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("unknown sort key 'quality' (expected epsilon, volume, robust_mean or "
                            "robust_p10)")));
  EXPECT_EQ(parse_grasp_sort_key("Robust_Mean"), GraspSortKey::kRobustMean);
  EXPECT_THAT(
      [] {
        RobustEpsilon(GraspProblem(testing::sphere_points(10, 1), ContactModel{}), 0.0,
                      EvaluatorKind::kFast);
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("robust radius must be finite and > 0")));
}

TEST(GraspMeasuresTest, AnLInfinityHullOutOfReachIsRefused) {
  ContactModel model;
  EXPECT_EQ(volume_out_of_reach(model, 5), "");  // L1: D m points
  model.metric = QualityMetric::kLinf;
  EXPECT_EQ(volume_out_of_reach(model, 4), "");  // 9^4 = 6561
  EXPECT_EQ(volume_out_of_reach(model, 5),
            "the L-infinity wrench space of 5 contacts with 8 edges has 59049 points, above 6561: "
            "its hull is out of reach");
}

// The measures stop where keep_going says so: grasps measured before keep their figures, the
// rest have none, and the figures taken are those of a run that was not stopped.
TEST(GraspMeasuresTest, MeasuresStopWhenKeepGoingSaysSo) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 2), ContactModel{});
  FastGraspEvaluator evaluator(problem);
  std::vector<Grasp> grasps;
  Random rng(3);
  while (grasps.size() < 6) {
    Grasp g{static_cast<std::int32_t>(rng.uniform_index(300)),
            static_cast<std::int32_t>(rng.uniform_index(300)),
            static_cast<std::int32_t>(rng.uniform_index(300)),
            static_cast<std::int32_t>(rng.uniform_index(300))};
    if (evaluator.epsilon(g) > 0.0) grasps.push_back(g);
  }
  MeasureParameters asked;
  asked.volume = Toggle::kOn;
  asked.robust_samples = 10;
  asked.robust_radius = 0.3;
  const auto all = measure_grasps(problem, grasps, asked, EvaluatorKind::kFast, 9);
  int asks = 0;
  const auto some = measure_grasps(problem, grasps, asked, EvaluatorKind::kFast, 9, [&] {
    return ++asks <= 8;  // 6 volumes, then 2 robust figures
  });
  EXPECT_EQ(asks, 9);
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    ASSERT_TRUE(some[i].volume.has_value());
    EXPECT_EQ(*some[i].volume, *all[i].volume);
    EXPECT_EQ(some[i].robust_mean.has_value(), i < 2) << i;
    if (i < 2) EXPECT_EQ(*some[i].robust_mean, *all[i].robust_mean);
  }
  const auto none =
      measure_grasps(problem, grasps, asked, EvaluatorKind::kFast, 9, [] { return false; });
  for (const GraspMeasures& m : none) EXPECT_FALSE(m.volume || m.robust_mean || m.robust_p10);
}

}  // namespace
}  // namespace graspga
