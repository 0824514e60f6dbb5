#include "apps/offline_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

TEST(OfflineOptionsTest, DefaultsAreThePapers) {
  const OfflineOptions o = parse_offline_options({});
  EXPECT_EQ(o.object, "duck");
  EXPECT_EQ(o.parameters.points, 1200);
  EXPECT_EQ(o.parameters.search.population, 100);
  EXPECT_EQ(o.parameters.search.generations, 100);
  EXPECT_EQ(o.parameters.search.crossover_probability, 0.9);
  EXPECT_EQ(o.parameters.search.mutation_probability, 0.48);
  EXPECT_EQ(o.parameters.search.selection, SelectionScheme::kPaper);
  EXPECT_EQ(o.parameters.contact_model.friction_half_angle_deg, 10.0);
  EXPECT_EQ(o.parameters.contact_model.cone_edges, 8);
  EXPECT_EQ(o.parameters.contact_model.metric, QualityMetric::kL1);
  EXPECT_EQ(o.parameters.top_k, 20);
  EXPECT_EQ(o.parameters.search.threads, 0);  // every core: the offline tool has the machine
}

TEST(OfflineOptionsTest, ParsesEveryOptionInBothForms) {
  const OfflineOptions o = parse_offline_options({"--object",
                                                  "torus",
                                                  "--points=400",
                                                  "--seed",
                                                  "9223372036854775807",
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
                                                  "--friction-half-angle-deg",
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
  EXPECT_EQ(o.parameters.points, 400);
  EXPECT_EQ(o.parameters.search.seed, 9223372036854775807ull);
  EXPECT_EQ(o.parameters.search.method, SearchMethod::kRandomSearch);
  EXPECT_EQ(o.parameters.search.population, 50);
  EXPECT_EQ(o.parameters.search.generations, 7);
  EXPECT_EQ(o.parameters.search.crossover_probability, 0.5);
  EXPECT_EQ(o.parameters.search.mutation_probability, 0.1);
  EXPECT_EQ(o.parameters.search.selection, SelectionScheme::kTournament);
  EXPECT_EQ(o.parameters.contact_model.friction_half_angle_deg, 15.0);
  EXPECT_EQ(o.parameters.contact_model.cone_edges, 4);
  EXPECT_EQ(o.parameters.contact_model.metric, QualityMetric::kLinf);
  EXPECT_EQ(o.parameters.top_k, 5);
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
  expect_usage_error({"--seed", "-1"}, "--seed: -1 is outside [0, 9223372036854775807]");
  expect_usage_error({"--seed", "18446744073709551615"},
                     "--seed: expected an integer, got '18446744073709551615'");
  expect_usage_error({"--population", "1"}, "--population: 1 is outside [2, 1000000]");
  expect_usage_error({"--generations", "0"}, "--generations: 0 is outside [1, 1000000]");
  expect_usage_error({"--crossover", "1.5"}, "--crossover: 1.5 is outside [0, 1]");
  expect_usage_error({"--crossover-probability", "-0.25"},
                     "--crossover-probability: -0.25 is outside [0, 1]");
  expect_usage_error({"--mutation", "nan"}, "--mutation: expected a finite number, got 'nan'");
  expect_usage_error({"--half-angle", "90"}, "--half-angle: 90 deg is outside (0, 90)");
  expect_usage_error({"--friction-half-angle-deg", "0"},
                     "--friction-half-angle-deg: 0 deg is outside (0, 90)");
  expect_usage_error({"--cone-edges", "2"}, "--cone-edges: 2 is outside [3, 64]");
  expect_usage_error({"--metric", "l2"}, "--metric: unknown value 'l2' (expected L1 or Linf)");
  expect_usage_error({"--method", "anneal"},
                     "--method: unknown value 'anneal' (expected ga, random, explore or climb)");
  expect_usage_error({"--selection", "roulette"}, "--selection: unknown value 'roulette'");
  expect_usage_error({"--mutation-scheme", "swap"},
                     "--mutation-scheme: unknown value 'swap' (expected galib or gene)");
  expect_usage_error({"--evaluator", "exact"}, "--evaluator: unknown value 'exact'");
  expect_usage_error({"--top_k", "3"}, "unknown argument '--top_k'");
  expect_usage_error({"--feedback-every", "3"}, "unknown argument '--feedback-every'");
  expect_usage_error({"--quiet=yes"}, "--quiet: takes no value");
  expect_usage_error({"--top-k", "-2"}, "--top-k: -2 is outside [0, 1000000]");
}

TEST(OfflineOptionsTest, ParsesTheExploreMethodAndTheMutationScheme) {
  const OfflineOptions o =
      parse_offline_options({"--method", "explore", "--mutation-scheme", "gene"});
  EXPECT_EQ(o.parameters.search.method, SearchMethod::kExplore);
  EXPECT_EQ(o.parameters.search.mutation, MutationScheme::kPerGene);
  EXPECT_EQ(parse_offline_options({}).parameters.search.mutation, MutationScheme::kGAlib);
}

TEST(OfflineOptionsTest, HelpIsRecognized) {
  EXPECT_TRUE(parse_offline_options({"--help"}).help);
  EXPECT_THAT(offline_usage(), HasSubstr("--selection paper|rank|tournament"));
  EXPECT_THAT(offline_usage(), HasSubstr("--method ga|random|explore"));
  EXPECT_THAT(offline_usage(), HasSubstr("--mutation-scheme galib|gene"));
  EXPECT_THAT(offline_usage(), HasSubstr("(default 0.9; [0, 1]); also --crossover"));
  EXPECT_THAT(offline_usage(), Not(HasSubstr("--feedback-every")));  // service only
}

TEST(OfflineOptionsTest, EveryOfflineFieldOfTheTableIsAnOption) {
  // Each field graspga-offline takes parses from its flag; a field added to the table is too.
  for (const RequestField& field : request_fields()) {
    if ((field.use & kUseOffline) == 0) continue;
    FieldValue sample = field.max_open ? field.min : field.max;
    if (field.type == FieldType::kChoice) sample = field.choices.back();
    if (field.min_open && field.max_open) {
      sample = (std::get<double>(field.min) + std::get<double>(field.max)) / 2;
    }
    if (field.type == FieldType::kText) sample = std::string("base_link");
    if (field.type == FieldType::kTuples) {
      // A valid tuple of each arity: a direction and a number, or a box.
      sample = RealTuples{field.arity == 6 ? std::vector<double>{0, 0, 0, 1, 1, 1}
                                           : std::vector<double>{0, 0, -1, 45}};
    }
    if (field.name == "max_span" || field.name == "min_separation") sample = 0.5;
    const std::string value = format_field_value(sample);
    std::vector<std::string> arguments{field.flag(), value};
    // Fields checked together with another: robust samples need a radius, a robust sort both.
    if (field.name == "robust_samples" || field.name == "sort_by")
      arguments.insert(arguments.end(), {"--robust-radius", "0.1"});
    if (field.name == "sort_by") arguments.insert(arguments.end(), {"--robust-samples", "4"});
    const OfflineOptions o = parse_offline_options(arguments);
    EXPECT_EQ(format_field_value(field.get(o.parameters)), value) << field.name;
  }
}

TEST(OfflineOptionsTest, RepeatedRegionFlagsAddRegionsAndLimitsAreCheckedTogether) {
  const OfflineOptions o = parse_offline_options(
      {"--exclude-halfspace", "0,0,-1,-0.02", "--exclude-halfspace=1,0,0,0.5", "--exclude-box",
       "0,0,0,1,1,1", "--approach", "0,0,-1,60", "--fingers", "3", "--max-span", "0.1"});
  ASSERT_EQ(o.parameters.hand.excluded_halfspaces.size(), 2u);
  EXPECT_EQ(o.parameters.hand.excluded_halfspaces[1].normal, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(o.parameters.hand.excluded_halfspaces[0].offset, -0.02);
  ASSERT_EQ(o.parameters.hand.excluded_boxes.size(), 1u);
  ASSERT_TRUE(o.parameters.hand.approach.has_value());
  EXPECT_EQ(o.parameters.hand.approach->max_angle_deg, 60.0);
  EXPECT_EQ(o.parameters.search.fingers, 3);

  const auto message = [](std::vector<std::string> args) {
    try {
      parse_offline_options(args);
    } catch (const UsageError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({"--approach", "0,0,-1,60", "--approach", "1,0,0,30"}),
            "--approach: 2 given, at most 1 allowed");
  EXPECT_EQ(message({"--exclude-box", "1,0,0,0,1,1"}), "--exclude-box: x0 = 1 is above x1 = 0");
  EXPECT_EQ(message({"--exclude-halfspace", "0,0,0,1"}),
            "--exclude-halfspace: the normal NX,NY,NZ is zero");
  EXPECT_EQ(message({"--exclude-halfspace", "0,0,1"}),
            "--exclude-halfspace: expected 4 numbers NX,NY,NZ,D, got 3");
  EXPECT_EQ(message({"--exclude-halfspace", "0,0,x,1"}),
            "--exclude-halfspace: expected NX,NY,NZ,D (4 numbers separated by commas), got "
            "'0,0,x,1'");
  EXPECT_EQ(message({"--approach", "0,0,1,0"}), "--approach: the angle 0 deg is outside (0, 180]");
  EXPECT_EQ(message({"--fingers", "6"}), "--fingers: 6 is outside [3, 5]");
  EXPECT_EQ(message({"--min-separation", "0.2", "--max-span", "0.1"}),
            "--min-separation: 0.2 is above max_span 0.1: no two contacts could keep both");
  EXPECT_EQ(message({"--frame-id", "base link"}),
            "--frame-id: 'base link' has the character ' ' (allowed: A-Z a-z 0-9 _ / . -)");
  EXPECT_EQ(message({"--unit", "cm"}), "--unit: unknown value 'cm' (expected m or mm)");
}

}  // namespace
}  // namespace graspga
