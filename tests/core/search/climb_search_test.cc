#include "core/search/climb_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/quality/fast_grasp_evaluator.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

SearchParameters climb_parameters(int population = 40, int generations = 10) {
  SearchParameters parameters;
  parameters.method = SearchMethod::kClimb;
  parameters.population = population;
  parameters.generations = generations;
  return parameters;
}

TEST(ClimbSearchTest, FindsBetterBestGraspsThanTheGaAndExplore) {
  // The property the method exists for: over 8 seeds at the paper's budget on a seeded
  // ellipsoid, its mean best epsilon is above the GA's and explore's, and it loses to neither
  // in more than 2 of the 8 runs.
  const GraspProblem problem(testing::ellipsoid_points(400, 0.06, 0.04, 0.03, 7), ContactModel{});
  auto best = [&](SearchMethod method, std::uint64_t seed) {
    FastGraspEvaluator evaluator(problem);
    SearchParameters parameters;
    parameters.method = method;
    Random rng(seed);
    const SearchResult r = run_search(evaluator, problem.points(), parameters, rng);
    return r.archive.best(1).front().epsilon;
  };
  double climb = 0.0, ga = 0.0, explore = 0.0;
  int losses = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const double c = best(SearchMethod::kClimb, seed);
    const double g = best(SearchMethod::kGeneticAlgorithm, seed);
    const double e = best(SearchMethod::kExplore, seed);
    climb += c;
    ga += g;
    explore += e;
    if (c < std::max(g, e)) ++losses;
  }
  EXPECT_GT(climb, ga);
  EXPECT_GT(climb, explore);
  EXPECT_LE(losses, 2);
}

TEST(ClimbSearchTest, WorksForEveryFingerCount) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 8), ContactModel{});
  for (int fingers = kMinFingers; fingers <= kMaxFingers; ++fingers) {
    FastGraspEvaluator evaluator(problem);
    SearchParameters parameters = climb_parameters(50, 20);
    parameters.fingers = fingers;
    Random rng(2);
    const SearchResult r = run_search(evaluator, problem.points(), parameters, rng);
    ASSERT_GT(r.archive.size(), 0u) << fingers;
    for (const auto& g : r.archive.best(r.archive.size())) {
      EXPECT_EQ(g.indices.fingers(), fingers);
      EXPECT_FALSE(g.indices.repeats_an_index());
    }
  }
}

}  // namespace
}  // namespace graspga
