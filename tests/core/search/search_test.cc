// run_search(): what both neighbourhood searches (explore, climb) promise alike: the budget spent
// on distinct grasps, the same run for a seed on any thread count, no hang on tiny point sets, a
// stop on request, and clear errors.
#include "core/search/search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/quality/fast_grasp_evaluator.h"
#include "tests/common/fake_evaluator.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class NeighbourhoodSearchTest : public ::testing::TestWithParam<SearchMethod> {
 protected:
  SearchParameters parameters(int population = 40, int generations = 10) const {
    SearchParameters p;
    p.method = GetParam();
    p.population = population;
    p.generations = generations;
    return p;
  }
};

PointSet line_points(Eigen::Index n) {
  PointSet points;
  points.positions = Eigen::Matrix3Xd::Zero(3, n);
  for (Eigen::Index i = 0; i < n; ++i) points.positions(0, i) = static_cast<double>(i);
  points.normals = Eigen::Matrix3Xd::Zero(3, n);
  points.normals.row(2).setOnes();
  return points;
}

TEST_P(NeighbourhoodSearchTest, SpendsTheBudgetOnGraspsNeverEvaluatedBefore) {
  testing::FakeEvaluator evaluator;
  Random rng(1);
  const SearchResult result = run_search(evaluator, line_points(300), parameters(), rng);
  EXPECT_EQ(result.evaluations, 40 * 11);
  EXPECT_EQ(result.distinct_evaluations, result.evaluations);
  EXPECT_EQ(evaluator.calls, result.evaluations);
  ASSERT_EQ(result.generations.size(), 11u);
  EXPECT_EQ(result.generations.back().unique_force_closure, result.archive.size());
  EXPECT_FALSE(result.stopped);
}

TEST_P(NeighbourhoodSearchTest, IsReproducibleBySeedAndIndependentOfThreads) {
  ContactModel model;
  model.cone_edges = 4;
  const GraspProblem problem(testing::ellipsoid_points(400, 0.06, 0.04, 0.03, 3), model);
  auto run = [&](std::uint64_t seed, int threads) {
    FastGraspEvaluator evaluator(problem);
    SearchParameters p = parameters(50, 8);
    p.threads = threads;
    Random rng(seed);
    return run_search(evaluator, problem.points(), p, rng);
  };
  const SearchResult a = run(5, 1), b = run(5, 2), c = run(6, 1);
  ASSERT_EQ(a.archive.size(), b.archive.size());
  const auto best_a = a.archive.best(100000), best_b = b.archive.best(100000);
  for (std::size_t i = 0; i < best_a.size(); ++i) {
    EXPECT_EQ(best_a[i].indices, best_b[i].indices);
    EXPECT_EQ(best_a[i].epsilon, best_b[i].epsilon);
  }
  EXPECT_NE(a.archive.size(), c.archive.size());
}

TEST_P(NeighbourhoodSearchTest, FallsBackToRepeatsOnTinyPointSets) {
  // 5 points have 5 distinct grasps: the budget cannot be spent on new ones, and must not hang.
  testing::FakeEvaluator evaluator(1);
  Random rng(3);
  const SearchResult result = run_search(evaluator, line_points(5), parameters(10, 3), rng);
  EXPECT_EQ(result.evaluations, 40);
  EXPECT_EQ(result.distinct_evaluations, 5);
  EXPECT_EQ(result.archive.size(), 5u);
}

TEST_P(NeighbourhoodSearchTest, StopsWhenTheCallbackSaysSo) {
  testing::FakeEvaluator evaluator;
  Random rng(4);
  int calls = 0;
  const SearchResult result = run_search(evaluator, line_points(100), parameters(), rng,
                                         [&](const GenerationReport&) { return ++calls < 3; });
  EXPECT_EQ(result.generations.size(), 3u);
  EXPECT_TRUE(result.stopped);
}

TEST_P(NeighbourhoodSearchTest, NeedsPositionsAndEnoughPoints) {
  testing::FakeEvaluator evaluator;
  Random rng(5);
  const std::string name = to_string(GetParam());
  EXPECT_THAT([&] { run_search(evaluator, 100, parameters(), rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("search method '" + name + "' needs the point positions")));
  EXPECT_THAT([&] { run_search(evaluator, line_points(3), parameters(), rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("point set has 3 points; a 4-finger grasp needs at least 4")));
  EXPECT_EQ(parse_search_method(name), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Methods, NeighbourhoodSearchTest,
                         ::testing::Values(SearchMethod::kExplore, SearchMethod::kClimb),
                         [](const auto& info) { return to_string(info.param); });

}  // namespace
}  // namespace graspga
