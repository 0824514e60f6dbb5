#include "app/offline_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(OfflineOptionsTest, DefaultsAreThePapers) {
  const OfflineOptions o = parse_offline_options({});
  EXPECT_EQ(o.object, "duck");
  EXPECT_EQ(o.points, 1200);
  EXPECT_EQ(o.search.population, 100);
  EXPECT_EQ(o.search.generations, 100);
  EXPECT_EQ(o.search.crossover_probability, 0.9);
  EXPECT_EQ(o.search.mutation_probability, 0.48);
  EXPECT_EQ(o.search.selection, SelectionScheme::kPaper);
  EXPECT_EQ(o.contact_model.friction_half_angle_deg, 10.0);
  EXPECT_EQ(o.contact_model.cone_edges, 8);
  EXPECT_EQ(o.contact_model.metric, QualityMetric::kL1);
  EXPECT_EQ(o.top_k, 20u);
}

TEST(OfflineOptionsTest, ParsesEveryOptionInBothForms) {
  const OfflineOptions o = parse_offline_options({"--object",
                                                  "torus",
                                                  "--points=400",
                                                  "--seed",
                                                  "18446744073709551615",
                                                  "--method",
                                                  "random",
                                                  "--population",
                                                  "50",
                                                  "--generations=7",
                                                  "--crossover",
                                                  "0.5",
                                                  "--mutation",
                                                  "0.1",
                                                  "--selection",
                                                  "tournament",
                                                  "--half-angle",
                                                  "15",
                                                  "--cone-edges",
                                                  "4",
                                                  "--metric",
                                                  "linf",
                                                  "--top-k",
                                                  "5",
                                                  "--json",
                                                  "-",
                                                  "--points-out",
                                                  "p.ply",
                                                  "-q"});
  EXPECT_EQ(o.object, "torus");
  EXPECT_EQ(o.points, 400);
  EXPECT_EQ(o.search.seed, 18446744073709551615ull);
  EXPECT_EQ(o.search.method, SearchMethod::kRandomSearch);
  EXPECT_EQ(o.search.population, 50);
  EXPECT_EQ(o.search.generations, 7);
  EXPECT_EQ(o.search.crossover_probability, 0.5);
  EXPECT_EQ(o.search.mutation_probability, 0.1);
  EXPECT_EQ(o.search.selection, SelectionScheme::kTournament);
  EXPECT_EQ(o.contact_model.friction_half_angle_deg, 15.0);
  EXPECT_EQ(o.contact_model.cone_edges, 4);
  EXPECT_EQ(o.contact_model.metric, QualityMetric::kLinf);
  EXPECT_EQ(o.top_k, 5u);
  EXPECT_EQ(o.json_path, "-");
  EXPECT_EQ(o.points_out_path, "p.ply");
  EXPECT_TRUE(o.quiet);
}

void expect_usage_error(std::vector<std::string> arguments, const std::string& message) {
  EXPECT_THAT([&] { parse_offline_options(arguments); },
              ThrowsMessage<UsageError>(HasSubstr(message)));
}

TEST(OfflineOptionsTest, BadArgumentsNameTheArgument) {
  expect_usage_error({"--frobnicate"}, "unknown argument '--frobnicate'");
  expect_usage_error({"--points"}, "--points: missing value");
  expect_usage_error({"--points", "many"}, "--points: expected an integer, got 'many'");
  expect_usage_error({"--points", "3"}, "--points: 3 is outside [4, 100000000]");
  expect_usage_error({"--seed", "-1"}, "--seed: expected a non-negative integer, got '-1'");
  expect_usage_error({"--population", "1"}, "--population: 1 is outside [2, 1000000]");
  expect_usage_error({"--generations", "0"}, "--generations: 0 is outside [1, 1000000]");
  expect_usage_error({"--crossover", "1.5"}, "--crossover: 1.500000 is outside [0, 1]");
  expect_usage_error({"--mutation", "nan"}, "--mutation: expected a finite number, got 'nan'");
  expect_usage_error({"--half-angle", "90"}, "--half-angle: 90.000000 is outside (0, 90) degrees");
  expect_usage_error({"--half-angle", "0"}, "--half-angle: 0.000000 is outside (0, 90)");
  expect_usage_error({"--cone-edges", "2"}, "--cone-edges: 2 is outside [3, 64]");
  expect_usage_error({"--metric", "l2"}, "--metric: unknown quality metric 'l2'");
  expect_usage_error({"--method", "anneal"}, "--method: unknown search method 'anneal'");
  expect_usage_error({"--selection", "roulette"}, "--selection: unknown selection scheme");
  expect_usage_error({"--mutation-scheme", "swap"},
                     "--mutation-scheme: unknown mutation scheme 'swap' (expected galib or gene)");
  expect_usage_error({"--top-k", "-2"}, "--top-k: -2 is outside [0, 1000000]");
}

TEST(OfflineOptionsTest, ParsesTheExploreMethodAndTheMutationScheme) {
  const OfflineOptions o =
      parse_offline_options({"--method", "explore", "--mutation-scheme", "gene"});
  EXPECT_EQ(o.search.method, SearchMethod::kExplore);
  EXPECT_EQ(o.search.mutation, MutationScheme::kPerGene);
  EXPECT_EQ(parse_offline_options({}).search.mutation, MutationScheme::kGAlib);
}

TEST(OfflineOptionsTest, HelpIsRecognized) {
  EXPECT_TRUE(parse_offline_options({"--help"}).help);
  EXPECT_THAT(offline_usage(), HasSubstr("--selection paper|rank|tournament"));
  EXPECT_THAT(offline_usage(), HasSubstr("--method ga|random|explore"));
  EXPECT_THAT(offline_usage(), HasSubstr("--mutation-scheme galib|gene"));
}

}  // namespace
}  // namespace graspga
