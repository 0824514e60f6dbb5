#include "core/explore_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "core/archive.h"
#include "core/fast_grasp_evaluator.h"
#include "core/genetic_algorithm.h"
#include "fake_evaluator.h"
#include "test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

SearchParameters explore_parameters(int population = 40, int generations = 10) {
  SearchParameters parameters;
  parameters.method = SearchMethod::kExplore;
  parameters.population = population;
  parameters.generations = generations;
  return parameters;
}

Eigen::Matrix3Xd line_positions(Eigen::Index n) {
  Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Zero(3, n);
  for (Eigen::Index i = 0; i < n; ++i) p(0, i) = static_cast<double>(i);
  return p;
}

TEST(ExploreSearchTest, SpendsTheBudgetOnGraspsNeverEvaluatedBefore) {
  testing::FakeEvaluator evaluator;
  Random rng(1);
  const SearchResult result =
      run_explore_search(evaluator, line_positions(300), explore_parameters(), rng);
  EXPECT_EQ(result.evaluations, 40 * 11);
  EXPECT_EQ(result.distinct_evaluations, result.evaluations);
  EXPECT_EQ(evaluator.calls, result.evaluations);
  ASSERT_EQ(result.generations.size(), 11u);
  EXPECT_EQ(result.generations.back().unique_force_closure, result.archive.size());
  EXPECT_FALSE(result.stopped);
}

TEST(ExploreSearchTest, MovesContactsToNearbyPoints) {
  // On a line of points with the fake evaluator, children differ from archived parents by
  // neighbour moves: most new force-closure grasps lie within a few indices of an older one.
  testing::FakeEvaluator evaluator(3);
  Random rng(2);
  const SearchResult result =
      run_explore_search(evaluator, line_positions(5000), explore_parameters(50, 20), rng);
  const auto all = result.archive.best(result.archive.size());
  int near = 0;
  for (const auto& a : all) {
    for (const auto& b : all) {
      int moved = 0, far = 0;
      for (int f = 0; f < 4; ++f) {
        const int d = std::abs(a.indices[static_cast<std::size_t>(f)] -
                               b.indices[static_cast<std::size_t>(f)]);
        moved += d != 0;
        far += d > kExploreNeighbours;
      }
      if (moved > 0 && far == 0) {
        ++near;
        break;
      }
    }
  }
  EXPECT_GT(near, static_cast<int>(all.size()) * 8 / 10);
}

TEST(ExploreSearchTest, IsReproducibleBySeedAndIndependentOfThreads) {
  const PointSet points = testing::ellipsoid_points(400, 0.06, 0.04, 0.03, 3);
  ContactModel model;
  model.cone_edges = 4;
  const GraspProblem problem(points, model);
  auto run = [&](std::uint64_t seed, int threads) {
    FastGraspEvaluator evaluator(problem);
    SearchParameters parameters = explore_parameters(50, 8);
    parameters.threads = threads;
    Random rng(seed);
    return run_search(evaluator, problem.points(), parameters, rng);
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

TEST(ExploreSearchTest, FindsFarMoreDistinctForceClosureGraspsThanThePaperGa) {
  // The property the method exists for, on a seeded analytic ellipsoid: at the paper's budget
  // it finds at least twice the GA's unique force-closure grasps, of no worse average epsilon,
  // spread over at least as many surface points.
  const PointSet points = testing::ellipsoid_points(800, 0.06, 0.04, 0.03, 7);
  ContactModel model;
  model.cone_edges = 4;
  const GraspProblem problem(points, model);
  auto run = [&](SearchMethod method) {
    FastGraspEvaluator evaluator(problem);
    SearchParameters parameters;
    parameters.method = method;
    Random rng(11);
    return run_search(evaluator, problem.points(), parameters, rng);
  };
  const SearchResult ga = run(SearchMethod::kGeneticAlgorithm);
  const SearchResult explore = run(SearchMethod::kExplore);
  auto average = [](const SearchResult& r) {
    double sum = 0.0;
    for (const auto& g : r.archive.best(r.archive.size())) sum += g.epsilon;
    return sum / static_cast<double>(r.archive.size());
  };
  auto contact_points = [](const SearchResult& r) {  // how much of the surface the grasps use
    std::set<std::int32_t> used;
    for (const auto& g : r.archive.best(r.archive.size()))
      used.insert(g.indices.begin(), g.indices.end());
    return used.size();
  };
  ASSERT_GT(ga.archive.size(), 0u);
  EXPECT_GE(explore.archive.size(), 2 * ga.archive.size());
  EXPECT_GE(average(explore), average(ga));
  EXPECT_GE(contact_points(explore), contact_points(ga));
  EXPECT_EQ(explore.evaluations, ga.evaluations);
}

TEST(ExploreSearchTest, FallsBackToRepeatsOnTinyPointSets) {
  // 5 points have 5 distinct grasps: the budget cannot be spent on new ones, and must not hang.
  testing::FakeEvaluator evaluator(1);
  Random rng(3);
  const SearchResult result =
      run_explore_search(evaluator, line_positions(5), explore_parameters(10, 3), rng);
  EXPECT_EQ(result.evaluations, 40);
  EXPECT_EQ(result.distinct_evaluations, 5);
  EXPECT_EQ(result.archive.size(), 5u);
}

TEST(ExploreSearchTest, StopsWhenTheCallbackSaysSo) {
  testing::FakeEvaluator evaluator;
  Random rng(4);
  int calls = 0;
  const SearchResult result =
      run_explore_search(evaluator, line_positions(100), explore_parameters(), rng,
                         [&](const GenerationReport&) { return ++calls < 3; });
  EXPECT_EQ(result.generations.size(), 3u);
  EXPECT_TRUE(result.stopped);
}

TEST(ExploreSearchTest, NeedsPositionsAndEnoughPoints) {
  testing::FakeEvaluator evaluator;
  Random rng(5);
  EXPECT_THAT([&] { run_search(evaluator, 100, explore_parameters(), rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("search method 'explore' needs the point positions")));
  EXPECT_THAT([&] { run_explore_search(evaluator, line_positions(3), explore_parameters(), rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("point set has 3 points; a 4-finger grasp needs at least 4")));
  EXPECT_EQ(parse_search_method("explore"), SearchMethod::kExplore);
  EXPECT_EQ(to_string(SearchMethod::kExplore), "explore");
}

}  // namespace
}  // namespace graspga
