#include "core/search/random_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "tests/common/fake_evaluator.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(RandomSearchTest, DrawsFourDistinctIndicesInRange) {
  Random rng(1);
  for (int k = 0; k < 10000; ++k) {
    const Grasp g = random_distinct_grasp(kDefaultFingers, 5, rng);
    EXPECT_EQ(std::set<int>(g.begin(), g.end()).size(), 4u);
    for (auto i : g) EXPECT_TRUE(i >= 0 && i < 5);
  }
}

TEST(RandomSearchTest, SpendsTheGaBudgetInBlocksOfThePopulation) {
  testing::FakeEvaluator evaluator;
  Random rng(2);
  SearchParameters parameters;
  parameters.method = SearchMethod::kRandomSearch;
  parameters.population = 30;
  parameters.generations = 7;
  const SearchResult result = run_random_search(evaluator, 200, parameters, rng);
  EXPECT_EQ(result.evaluations, 30 * 8);
  EXPECT_EQ(evaluator.calls, result.distinct_evaluations);  // each distinct grasp once
  EXPECT_LE(result.distinct_evaluations, 30 * 8);
  ASSERT_EQ(result.generations.size(), 8u);
  for (std::size_t g = 0; g < 8; ++g) {
    EXPECT_EQ(result.generations[g].generation, static_cast<int>(g));
    EXPECT_EQ(result.generations[g].evaluations, static_cast<std::int64_t>(30 * (g + 1)));
  }
  EXPECT_GT(result.archive.size(), 0u);
  EXPECT_EQ(result.generations.back().unique_force_closure, result.archive.size());
  EXPECT_FALSE(result.stopped);
}

TEST(RandomSearchTest, IsReproducibleBySeed) {
  SearchParameters parameters;
  parameters.method = SearchMethod::kRandomSearch;
  parameters.population = 20;
  parameters.generations = 5;
  auto run = [&](std::uint64_t seed) {
    testing::FakeEvaluator evaluator;
    Random rng(seed);
    return run_random_search(evaluator, 100, parameters, rng);
  };
  const SearchResult a = run(3), b = run(3), c = run(4);
  ASSERT_EQ(a.archive.size(), b.archive.size());
  const auto best_a = a.archive.best(1000), best_b = b.archive.best(1000);
  for (std::size_t i = 0; i < best_a.size(); ++i) EXPECT_EQ(best_a[i].indices, best_b[i].indices);
  EXPECT_NE(a.archive.best(1000).front().indices, c.archive.best(1000).front().indices);
}

TEST(RandomSearchTest, StopsWhenTheCallbackSaysSo) {
  testing::FakeEvaluator evaluator;
  Random rng(2);
  SearchParameters parameters;
  parameters.method = SearchMethod::kRandomSearch;
  const SearchResult result = run_random_search(
      evaluator, 100, parameters, rng, [](const GenerationReport& g) { return g.generation < 2; });
  EXPECT_EQ(result.generations.size(), 3u);
  EXPECT_EQ(result.evaluations, 300);
  EXPECT_TRUE(result.stopped);
}

TEST(RandomSearchTest, RejectsBadInputs) {
  testing::FakeEvaluator evaluator;
  Random rng(1);
  SearchParameters parameters;
  EXPECT_THAT([&] { run_random_search(evaluator, 3, parameters, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("point set has 3 points")));
  parameters.population = 1;
  EXPECT_THAT([&] { run_random_search(evaluator, 10, parameters, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("population 1 is below 2")));
}

}  // namespace
}  // namespace graspga
