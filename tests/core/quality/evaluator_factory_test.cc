#include "core/quality/evaluator_factory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/quality/fast_grasp_evaluator.h"
#include "core/search/random_search.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(EvaluatorFactoryTest, NamesRoundTrip) {
  for (const EvaluatorKind kind : {EvaluatorKind::kQhull, EvaluatorKind::kFast}) {
    EXPECT_EQ(parse_evaluator_kind(to_string(kind)), kind);
  }
  EXPECT_EQ(to_string(EvaluatorKind::kQhull), "qhull");
  EXPECT_EQ(to_string(EvaluatorKind::kFast), "fast");
  EXPECT_THAT([] { parse_evaluator_kind("gjk"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("unknown evaluator 'gjk' (expected qhull or fast)")));
}

TEST(EvaluatorFactoryTest, MakesEvaluatorsOfEachKindThatAgree) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 42), ContactModel{});
  const auto qhull = make_evaluator(problem, EvaluatorKind::kQhull);
  const auto fast = make_evaluator(problem, EvaluatorKind::kFast);
  EXPECT_NE(dynamic_cast<QhullGraspEvaluator*>(qhull.get()), nullptr);
  EXPECT_NE(dynamic_cast<FastGraspEvaluator*>(fast.get()), nullptr);
  Random rng(3);
  int closure = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Grasp g = random_distinct_grasp(kDefaultFingers, problem.size(), rng);
    const double reference = qhull->epsilon(g);
    closure += reference > 0.0;
    EXPECT_NEAR(fast->epsilon(g), reference, 1e-9 * reference);
  }
  EXPECT_GT(closure, 3);
}

}  // namespace
}  // namespace graspga
