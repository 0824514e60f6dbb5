#include "core/search/genetic_algorithm.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>

#include "tests/common/fake_evaluator.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Goldberg's prescale by hand: scores {1, 2, 3, 6}, average 3, max 6, c = 1.2. The worst stays
// >= 0 ((1.2 * 3 - 6) / 0.2 = -12 < 1), so a = 0.2 * 3 / 3 = 0.2, b = 3 * (6 - 3.6) / 3 = 2.4.
TEST(LinearScalingTest, MatchesGoldbergsPrescale) {
  const auto scaled = linear_scaling({1.0, 2.0, 3.0, 6.0}, 1.2);
  const std::array<double, 4> expected{2.6, 2.8, 3.0, 3.6};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(scaled[i], expected[i], 1e-15);
  const double average = std::accumulate(scaled.begin(), scaled.end(), 0.0) / 4.0;
  EXPECT_NEAR(average, 3.0, 1e-15);              // the average is kept
  EXPECT_NEAR(scaled[3], 1.2 * average, 1e-15);  // the best becomes c times it
}

TEST(LinearScalingTest, ScalesAsMuchAsPossibleWhenTheWorstWouldGoNegative) {
  // {0, 0, 0, 10}, c = 1.2: average 2.5, (1.2 * 2.5 - 10) / 0.2 = -35 < 0 = min, so the best
  // can be c times the average: a = 0.2 * 2.5 / 7.5, b = 2.5 * (10 - 3) / 7.5.
  const auto first = linear_scaling({0.0, 0.0, 0.0, 10.0}, 1.2);
  EXPECT_NEAR(first[0], 2.5 * 7.0 / 7.5, 1e-14);
  EXPECT_NEAR(first[3], 1.2 * 2.5, 1e-14);
  // {0, 10, 10, 10}, c = 3: average 7.5, (22.5 - 10) / 2 = 6.25 > 0 = min, so the worst maps
  // to 0 and the average is kept.
  const auto second = linear_scaling({0.0, 10.0, 10.0, 10.0}, 3.0);
  EXPECT_NEAR(second[0], 0.0, 1e-14);
  EXPECT_NEAR(std::accumulate(second.begin(), second.end(), 0.0) / 4.0, 7.5, 1e-14);
}

TEST(LinearScalingTest, EqualScoresAreCopied) {
  EXPECT_EQ(linear_scaling({0.0, 0.0, 0.0}, 1.2), (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(linear_scaling({0.3, 0.3}, 1.2), (std::vector<double>{0.3, 0.3}));
}

TEST(ParentSelectorTest, PaperSchemePicksOnlyTheBestTiesUniformly) {
  const std::vector<double> fitness{0.1, 0.5, 0.2, 0.5, 0.0, 0.5, 0.3, 0.4, 0.1, 0.2};
  const ParentSelector selector(fitness, SelectionScheme::kPaper);
  Random rng(1);
  std::array<int, 10> counts{};
  const int draws = 30000;
  for (int k = 0; k < draws; ++k) ++counts[selector.select(rng)];
  for (std::size_t i : {0, 2, 4, 6, 7, 8, 9}) EXPECT_EQ(counts[i], 0);
  for (std::size_t i : {1, 3, 5})
    EXPECT_NEAR(counts[i], draws / 3.0, 4.0 * std::sqrt(draws * 2.0 / 9.0));
}

TEST(ParentSelectorTest, RankSchemeIsProportionalToRank) {
  const std::vector<double> fitness{0.4, 0.1, 0.3, 0.2};  // ranks 4, 1, 3, 2
  const ParentSelector selector(fitness, SelectionScheme::kRankProportional);
  Random rng(2);
  std::array<int, 4> counts{};
  const int draws = 100000;
  for (int k = 0; k < draws; ++k) ++counts[selector.select(rng)];
  const std::array<double, 4> rank{4, 1, 3, 2};
  for (std::size_t i = 0; i < 4; ++i) {
    const double p = rank[i] / 10.0;
    EXPECT_NEAR(counts[i], draws * p, 4.0 * std::sqrt(draws * p * (1 - p)));
  }
}

TEST(ParentSelectorTest, TournamentPrefersTheFitter) {
  const std::vector<double> fitness{0.0, 1.0, 2.0};
  const ParentSelector selector(fitness, SelectionScheme::kTournament);
  Random rng(3);
  std::array<int, 3> counts{};
  const int draws = 90000;
  for (int k = 0; k < draws; ++k) ++counts[selector.select(rng)];
  // P(best of two uniform picks) = 1/9, 3/9, 5/9.
  EXPECT_NEAR(counts[0], draws / 9.0, 800);
  EXPECT_NEAR(counts[1], draws * 3 / 9.0, 800);
  EXPECT_NEAR(counts[2], draws * 5 / 9.0, 800);
}

TEST(CrossoverTest, OnePointCutIsUniformOverAllFivePositions) {
  const Grasp mom{0, 1, 2, 3}, dad{10, 11, 12, 13};
  Random rng(4);
  std::array<int, 5> cuts{};
  const int draws = 50000;
  for (int k = 0; k < draws; ++k) {
    Grasp sis, bro;
    one_point_crossover(mom, dad, sis, bro, rng);
    int cut = 0;
    while (cut < 4 && sis[static_cast<std::size_t>(cut)] == mom[static_cast<std::size_t>(cut)])
      ++cut;
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(sis[i], static_cast<int>(i) < cut ? mom[i] : dad[i]);
      EXPECT_EQ(bro[i], static_cast<int>(i) < cut ? dad[i] : mom[i]);
    }
    ++cuts[static_cast<std::size_t>(cut)];
  }
  for (int c : cuts) EXPECT_NEAR(c, draws / 5.0, 4.0 * std::sqrt(draws * 0.16));
}

TEST(MutationTest, PaperRateReplacesTwoDrawnPositions) {
  Random rng(5);
  for (int k = 0; k < 2000; ++k) {
    Grasp g{0, 1, 2, 3};
    EXPECT_EQ(flip_mutation(g, 0.48, 1000000, rng), 2);  // ceil(0.48 * 4)
    int changed = 0;
    for (std::size_t i = 0; i < 4; ++i) changed += g[i] != static_cast<int>(i);
    EXPECT_LE(changed, 2);
    EXPECT_GE(changed, 1);  // positions drawn with replacement may coincide
  }
  Grasp g{0, 1, 2, 3};
  EXPECT_EQ(flip_mutation(g, 0.25, 10, rng), 1);
  EXPECT_EQ(flip_mutation(g, 0.0, 10, rng), 0);
  EXPECT_EQ(flip_mutation(g, 1.0, 10, rng), 4);
}

TEST(MutationTest, LowRateFlipsEachGeneIndependently) {
  Random rng(6);
  int total = 0;
  const int draws = 20000;
  for (int k = 0; k < draws; ++k) {
    Grasp g{0, 1, 2, 3};
    total += flip_mutation(g, 0.1, 100, rng);
  }
  EXPECT_NEAR(total, draws * 0.4, 4.0 * std::sqrt(draws * 4 * 0.09));
}

SearchParameters small_parameters() {
  SearchParameters parameters;
  parameters.population = 40;
  parameters.generations = 25;
  return parameters;
}

TEST(GeneticAlgorithmTest, CountsPopulationTimesGenerationsPlusOne) {
  testing::FakeEvaluator evaluator;
  Random rng(7);
  const SearchResult result = run_genetic_algorithm(evaluator, 500, small_parameters(), rng);
  EXPECT_EQ(result.evaluations, 40 * 26);
  ASSERT_EQ(result.generations.size(), 26u);
  EXPECT_EQ(result.generations.front().generation, 0);
  EXPECT_EQ(result.generations.front().evaluations, 40);
  EXPECT_EQ(result.generations.back().evaluations, 40 * 26);
  EXPECT_FALSE(result.stopped);
}

TEST(GeneticAlgorithmTest, ElitismKeepsTheBestAndProgressIsMonotone) {
  testing::FakeEvaluator evaluator(3);
  Random rng(8);
  const SearchResult result = run_genetic_algorithm(evaluator, 500, small_parameters(), rng);
  for (std::size_t g = 1; g < result.generations.size(); ++g) {
    EXPECT_GE(result.generations[g].best_epsilon, result.generations[g - 1].best_epsilon);
    EXPECT_GE(result.generations[g].unique_force_closure,
              result.generations[g - 1].unique_force_closure);
  }
  const auto best = result.archive.best(1);
  ASSERT_FALSE(best.empty());
  EXPECT_EQ(result.generations.back().best_epsilon, best.front().epsilon);
  EXPECT_GT(result.final_population_force_closure, 0u);
}

TEST(GeneticAlgorithmTest, IsReproducibleBySeedBitForBit) {
  auto run = [](std::uint64_t seed) {
    testing::FakeEvaluator evaluator;
    Random rng(seed);
    return run_genetic_algorithm(evaluator, 500, small_parameters(), rng);
  };
  const SearchResult a = run(9), b = run(9), c = run(10);
  ASSERT_EQ(a.generations.size(), b.generations.size());
  for (std::size_t g = 0; g < a.generations.size(); ++g) {
    EXPECT_EQ(a.generations[g].best_grasp, b.generations[g].best_grasp);
    EXPECT_EQ(a.generations[g].mean_fitness, b.generations[g].mean_fitness);
  }
  EXPECT_EQ(a.archive.size(), b.archive.size());
  bool differs = a.archive.size() != c.archive.size();
  for (std::size_t g = 0; g < a.generations.size() && !differs; ++g)
    differs = a.generations[g].mean_fitness != c.generations[g].mean_fitness;
  EXPECT_TRUE(differs);
}

TEST(GeneticAlgorithmTest, EveryOptionalSchemeRunsAndOddPopulationsWork) {
  for (auto scheme : {SelectionScheme::kRankProportional, SelectionScheme::kTournament}) {
    testing::FakeEvaluator evaluator;
    Random rng(11);
    SearchParameters parameters = small_parameters();
    parameters.selection = scheme;
    parameters.population = 41;
    const SearchResult result = run_genetic_algorithm(evaluator, 300, parameters, rng);
    EXPECT_EQ(result.evaluations, 41 * 26);
    EXPECT_GT(result.archive.size(), 0u);
  }
}

TEST(GeneticAlgorithmTest, PerGeneMutationFlipsEachGeneIndependently) {
  // The textbook reading of "mutation 0.48": a Binomial(4, 0.48) number of genes, unlike
  // GAlib's fixed ceil(0.48 * 4) = 2 positions.
  Random rng(21);
  std::array<int, 5> histogram{};
  const int trials = 40000;
  for (int t = 0; t < trials; ++t) {
    Grasp g{0, 0, 0, 0};
    ++histogram[static_cast<std::size_t>(
        flip_mutation(g, 0.48, 1000, rng, MutationScheme::kPerGene))];
  }
  const double p = 0.48;
  const std::array<double, 5> binomial = {std::pow(1 - p, 4), 4 * p * std::pow(1 - p, 3),
                                          6 * p * p * std::pow(1 - p, 2), 4 * p * p * p * (1 - p),
                                          std::pow(p, 4)};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(histogram[k] / static_cast<double>(trials), binomial[k], 0.01) << k << " flips";
  }
  Grasp g{0, 0, 0, 0};
  EXPECT_EQ(flip_mutation(g, 0.48, 1000, rng, MutationScheme::kGAlib), 2);
  EXPECT_EQ(parse_mutation_scheme("gene"), MutationScheme::kPerGene);
  EXPECT_EQ(to_string(MutationScheme::kGAlib), "galib");
  EXPECT_THAT([] { parse_mutation_scheme("swap"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("unknown mutation scheme 'swap' (expected galib or gene)")));
}

TEST(GeneticAlgorithmTest, StopsWhenTheCallbackSaysSo) {
  testing::FakeEvaluator evaluator;
  Random rng(12);
  std::vector<int> seen;
  const SearchResult result = run_genetic_algorithm(evaluator, 500, small_parameters(), rng,
                                                    [&](const GenerationReport& g) {
                                                      seen.push_back(g.generation);
                                                      return g.generation < 3;
                                                    });
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(result.generations.size(), 4u);
  EXPECT_EQ(result.evaluations, 160);
  EXPECT_TRUE(result.stopped);
}

TEST(GeneticAlgorithmTest, RejectsBadParametersWithTheirNames) {
  testing::FakeEvaluator evaluator;
  Random rng(1);
  SearchParameters p = small_parameters();
  p.generations = 0;
  EXPECT_THAT([&] { run_genetic_algorithm(evaluator, 10, p, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("generations 0 is below 1")));
  p = small_parameters();
  p.crossover_probability = 1.5;
  EXPECT_THAT([&] { run_genetic_algorithm(evaluator, 10, p, rng); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("crossover probability 1.500000 is outside [0, 1]")));
  p = small_parameters();
  p.mutation_probability = -0.1;
  EXPECT_THAT([&] { run_genetic_algorithm(evaluator, 10, p, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("mutation probability")));
  EXPECT_THAT([] { parse_search_method("hill"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown search method 'hill'")));
  EXPECT_THAT(
      [] { parse_selection_scheme("roulette"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("unknown selection scheme 'roulette'")));
}

TEST(GeneticAlgorithmTest, ArchiveOnARealObjectHoldsDistinctForceClosureGraspsWithTheirEpsilon) {
  const GraspProblem problem(testing::ellipsoid_points(400, 1.5, 1.0, 0.7, 13), ContactModel{});
  QhullGraspEvaluator evaluator(problem);
  Random rng(13);
  SearchParameters parameters;
  parameters.population = 30;
  parameters.generations = 15;
  const SearchResult result = run_search(evaluator, problem.size(), parameters, rng);
  const auto all = result.archive.best(result.archive.size());
  ASSERT_GT(all.size(), 0u);
  std::set<Grasp> distinct;
  QhullGraspEvaluator check(problem);
  for (const ArchivedGrasp& grasp : all) {
    EXPECT_TRUE(std::is_sorted(grasp.indices.begin(), grasp.indices.end()));
    EXPECT_FALSE(has_repeated_index(grasp.indices));
    EXPECT_GT(grasp.epsilon, 0.0);
    EXPECT_NEAR(check.epsilon(grasp.indices), grasp.epsilon, 1e-12 * grasp.epsilon);
    distinct.insert(grasp.indices);
  }
  EXPECT_EQ(distinct.size(), all.size());
  EXPECT_LE(static_cast<std::int64_t>(all.size()), result.evaluations);
}

}  // namespace
}  // namespace graspga

namespace graspga {
namespace {

TEST(GeneticAlgorithmTest, ResultsDoNotDependOnTheThreadCount) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 21), ContactModel{});
  auto run = [&](int threads) {
    QhullGraspEvaluator evaluator(problem);
    Random rng(21);
    SearchParameters parameters;
    parameters.population = 24;
    parameters.generations = 6;
    parameters.threads = threads;
    return run_search(evaluator, problem.size(), parameters, rng);
  };
  const SearchResult one = run(1), four = run(4);
  ASSERT_EQ(one.generations.size(), four.generations.size());
  for (std::size_t g = 0; g < one.generations.size(); ++g) {
    EXPECT_EQ(one.generations[g].mean_fitness, four.generations[g].mean_fitness);
    EXPECT_EQ(one.generations[g].best_grasp, four.generations[g].best_grasp);
  }
  const auto a = one.archive.best(1000), b = four.archive.best(1000);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].indices, b[i].indices);
    EXPECT_EQ(a[i].epsilon, b[i].epsilon);
  }
}

TEST(GeneticAlgorithmTest, EachDistinctGraspIsComputedOnce) {
  testing::FakeEvaluator evaluator;
  Random rng(22);
  SearchParameters parameters;
  parameters.population = 50;
  parameters.generations = 30;
  const SearchResult result = run_genetic_algorithm(evaluator, 40, parameters, rng);
  EXPECT_EQ(result.evaluations, 50 * 31);
  EXPECT_EQ(evaluator.calls, result.distinct_evaluations);
  // Elites, copies and re-found grasps are not computed again.
  EXPECT_LT(result.distinct_evaluations, result.evaluations);
}

TEST(GeneticAlgorithmTest, RejectsABadThreadCount) {
  testing::FakeEvaluator evaluator;
  Random rng(1);
  SearchParameters parameters;
  parameters.threads = -1;
  EXPECT_THAT([&] { run_genetic_algorithm(evaluator, 10, parameters, rng); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("threads -1 is outside [0, 1024]")));
}

}  // namespace
}  // namespace graspga
