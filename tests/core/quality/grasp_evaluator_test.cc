#include "core/quality/grasp_evaluator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/search/random_search.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// Force-closure grasps of a problem found by random trial (seeded).
std::vector<Grasp> force_closure_grasps(const GraspProblem& problem, std::size_t wanted,
                                        std::uint64_t seed) {
  QhullGraspEvaluator evaluator(problem);
  Random rng(seed);
  std::vector<Grasp> found;
  for (int trial = 0; trial < 20000 && found.size() < wanted; ++trial) {
    const Grasp grasp = random_distinct_grasp(kDefaultFingers, problem.size(), rng);
    if (evaluator.epsilon(grasp) > 0.0) found.push_back(grasp);
  }
  return found;
}

class GraspEvaluatorTest : public ::testing::Test {
 protected:
  PointSet points_ = testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 42);
};

TEST_F(GraspEvaluatorTest, ProblemValidatesItsInputs) {
  PointSet bad = points_;
  bad.normals.col(7).setZero();
  EXPECT_THAT([&] { GraspProblem(bad, ContactModel{}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("normal of point 7 is zero")));
  ContactModel model;
  model.cone_edges = 1;
  EXPECT_THAT([&] { GraspProblem(points_, model); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("cone edges 1")));
}

TEST_F(GraspEvaluatorTest, ProblemTakesAGivenTorqueFrame) {
  WrenchFrame frame = make_wrench_frame(points_.positions);
  frame.torque_scale = 1.0;
  const GraspProblem problem(points_, ContactModel{}, frame);
  EXPECT_EQ(problem.frame().torque_scale, 1.0);
  const GraspProblem normalized(points_, ContactModel{});
  const Grasp grasp{0, 50, 100, 150};
  // Forces agree; torques differ by the torque scale the default frame divides by.
  const auto a = problem.wrenches(grasp), b = normalized.wrenches(grasp);
  EXPECT_TRUE(a.topRows<3>().isApprox(b.topRows<3>()));
  EXPECT_TRUE(a.bottomRows<3>().isApprox(b.bottomRows<3>() * normalized.frame().torque_scale));
  frame.torque_scale = 0.0;
  EXPECT_THAT([&] { GraspProblem(points_, ContactModel{}, frame); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("wrench frame torque scale 0.000000 is not a positive number")));
  frame.torque_scale = 1.0;
  frame.centroid.x() = std::nan("");
  EXPECT_THAT(
      [&] { GraspProblem(points_, ContactModel{}, frame); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("wrench frame centroid is not finite")));
}

TEST_F(GraspEvaluatorTest, FindsForceClosureGraspsOnAnEllipsoid) {
  const GraspProblem problem(points_, ContactModel{});
  EXPECT_EQ(force_closure_grasps(problem, 20, 1).size(), 20u);
}

TEST_F(GraspEvaluatorTest, RepeatedIndicesAndTwoContactsAreNeverForceClosure) {
  const GraspProblem problem(points_, ContactModel{});
  QhullGraspEvaluator evaluator(problem);
  const auto found = force_closure_grasps(problem, 30, 2);
  ASSERT_FALSE(found.empty());
  for (const Grasp& g : found) {
    EXPECT_EQ(evaluator.epsilon({g[0], g[1], g[2], g[0]}), 0.0);
    EXPECT_EQ(evaluator.epsilon({g[0], g[1], g[0], g[1]}), 0.0);
    // Two contacts alone: the hull of their 2m edge wrenches never holds the origin inside.
    QhullQuality hull;
    const auto w = problem.wrenches(g);
    const int m = problem.model().cone_edges;
    EXPECT_EQ(hull.evaluate(w.leftCols(2 * m)).epsilon, 0.0);
  }
}

TEST_F(GraspEvaluatorTest, RejectsIndicesOutsideThePointSet) {
  const GraspProblem problem(points_, ContactModel{});
  QhullGraspEvaluator evaluator(problem);
  EXPECT_THAT(
      [&] {
        evaluator.epsilon({0, 1, 2, 300});
      },
      ThrowsMessage<std::out_of_range>(HasSubstr("grasp index 300")));
}

TEST(GraspEvaluatorFrictionless, ContactsOnASphereWithoutFrictionAreNeverForceClosure) {
  ContactModel model;
  model.friction_half_angle_deg = 0.0;
  const GraspProblem problem(testing::sphere_points(200, 5), model);
  QhullGraspEvaluator evaluator(problem);
  Random rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    EXPECT_EQ(evaluator.epsilon(random_distinct_grasp(kDefaultFingers, problem.size(), rng)), 0.0);
  }
}

TEST_F(GraspEvaluatorTest, EpsilonIsInvariantUnderTranslationScalingAndPermutation) {
  const GraspProblem problem(points_, ContactModel{});
  PointSet moved = points_;
  moved.positions = (3.7 * points_.positions).colwise() + Eigen::Vector3d(10.0, -4.0, 2.5);
  const GraspProblem moved_problem(moved, ContactModel{});
  QhullGraspEvaluator evaluator(problem);
  QhullGraspEvaluator moved_evaluator(moved_problem);
  for (const Grasp& g : force_closure_grasps(problem, 40, 3)) {
    const double epsilon = evaluator.epsilon(g);
    EXPECT_NEAR(moved_evaluator.epsilon(g), epsilon, 1e-12 * epsilon + 1e-15);
    Grasp permuted{g[2], g[0], g[3], g[1]};
    EXPECT_NEAR(evaluator.epsilon(permuted), epsilon, 1e-12 * epsilon + 1e-15);
  }
}

TEST_F(GraspEvaluatorTest, EpsilonGrowsWithFrictionAndWithConeEdges) {
  ContactModel low, high, fine;
  low.friction_half_angle_deg = 10.0;
  high.friction_half_angle_deg = 20.0;
  low.cone_edges = high.cone_edges = 4;
  fine = low;
  fine.cone_edges = 8;
  const GraspProblem p_low(points_, low), p_high(points_, high), p_fine(points_, fine);
  QhullGraspEvaluator e_low(p_low), e_high(p_high), e_fine(p_fine);
  Random rng(4);
  int force_closure = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Grasp g = random_distinct_grasp(kDefaultFingers, points_.size(), rng);
    const double eps = e_low.epsilon(g);
    force_closure += eps > 0.0;
    EXPECT_GE(e_high.epsilon(g), eps - 1e-13) << "friction 20 deg below 10 deg";
    EXPECT_GE(e_fine.epsilon(g), eps - 1e-13) << "8 edges below 4";
  }
  EXPECT_GT(force_closure, 5);
}

TEST_F(GraspEvaluatorTest, L1NeverExceedsLinf) {
  ContactModel l1, linf;
  l1.cone_edges = linf.cone_edges = 4;
  linf.metric = QualityMetric::kLinf;
  const GraspProblem p_l1(points_, l1), p_linf(points_, linf);
  QhullGraspEvaluator e_l1(p_l1), e_linf(p_linf);
  const auto found = force_closure_grasps(p_l1, 15, 6);
  ASSERT_EQ(found.size(), 15u);
  Random rng(6);
  std::vector<Grasp> grasps = found;
  for (int k = 0; k < 15; ++k)
    grasps.push_back(random_distinct_grasp(kDefaultFingers, points_.size(), rng));
  for (const Grasp& g : grasps) {
    const double a = e_l1.epsilon(g);
    const double b = e_linf.epsilon(g);
    EXPECT_LE(a, b + 1e-13);
    if (a > 0.0) {
      EXPECT_GT(b, 0.0);
    }
  }
}

TEST_F(GraspEvaluatorTest, ClonesAreIndependentAndAgree) {
  const GraspProblem problem(points_, ContactModel{});
  QhullGraspEvaluator evaluator(problem);
  const auto clone = evaluator.clone();
  for (const Grasp& g : force_closure_grasps(problem, 5, 9)) {
    EXPECT_EQ(clone->epsilon(g), evaluator.epsilon(g));
  }
}

}  // namespace
}  // namespace graspga
