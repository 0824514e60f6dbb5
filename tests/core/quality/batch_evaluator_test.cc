#include "core/quality/batch_evaluator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/search/random_search.h"
#include "tests/common/fake_evaluator.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

TEST(BatchEvaluatorTest, AgreesWithOneThreadInOrder) {
  const GraspProblem problem(testing::ellipsoid_points(200, 1.2, 1.0, 0.8, 5), ContactModel{});
  QhullGraspEvaluator reference(problem);
  Random rng(5);
  std::vector<Grasp> grasps;
  for (int i = 0; i < 300; ++i)
    grasps.push_back(random_distinct_grasp(kDefaultFingers, problem.size(), rng));
  std::vector<double> expected(grasps.size());
  for (std::size_t i = 0; i < grasps.size(); ++i) expected[i] = reference.epsilon(grasps[i]);
  for (int threads : {1, 2, 3, 8}) {
    QhullGraspEvaluator evaluator(problem);
    BatchEvaluator batch(evaluator, threads);
    EXPECT_EQ(batch.threads(), threads);
    std::vector<double> got;
    for (int repeat = 0; repeat < 3; ++repeat) {
      batch.evaluate(grasps, got);
      EXPECT_EQ(got, expected) << threads << " threads";
    }
  }
}

TEST(BatchEvaluatorTest, RethrowsAnEvaluatorErrorOnTheCallingThread) {
  const GraspProblem problem(testing::sphere_points(20, 1), ContactModel{});
  QhullGraspEvaluator evaluator(problem);
  BatchEvaluator batch(evaluator, 3);
  std::vector<Grasp> grasps(40, Grasp{0, 1, 2, 3});
  grasps[33] = Grasp{0, 1, 2, 20};
  std::vector<double> out;
  EXPECT_THAT([&] { batch.evaluate(grasps, out); },
              ::testing::ThrowsMessage<std::out_of_range>(::testing::HasSubstr("grasp index 20")));
  grasps[33] = Grasp{0, 1, 2, 4};
  EXPECT_NO_THROW(batch.evaluate(grasps, out));  // usable after an error
}

TEST(BatchEvaluatorTest, EmptyBatchIsFine) {
  testing::FakeEvaluator evaluator;
  BatchEvaluator batch(evaluator, 4);
  std::vector<double> out{1.0};
  batch.evaluate({}, out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace graspga
