#include "core/search/explore_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "core/quality/fast_grasp_evaluator.h"
#include "core/search/archive.h"
#include "core/search/genetic_algorithm.h"
#include "tests/common/fake_evaluator.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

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

}  // namespace
}  // namespace graspga
