#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "core/request/plan_parameters.h"

namespace graspga {
namespace {

const RequestField& field(const std::string& name) {
  const RequestField* found = find_request_field(name);
  if (found == nullptr) throw std::logic_error("no field " + name);
  return *found;
}

std::string error_of(const RequestField& f, const std::string& text) {
  try {
    parse_field_text(f, text);
  } catch (const FieldError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(RequestTableTest, NamesAndAliasesAreUniqueAndFlagsFollowNames) {
  std::set<std::string> seen;
  for (const RequestField& f : request_fields()) {
    EXPECT_TRUE(seen.insert(f.name).second) << f.name;
    for (const std::string& alias : f.aliases) EXPECT_TRUE(seen.insert(alias).second) << alias;
    std::string flag = "--" + f.name;
    for (char& c : flag) c = c == '_' ? '-' : c;
    EXPECT_EQ(f.flag(), flag);
    EXPECT_FALSE(f.help.empty()) << f.name;
  }
  EXPECT_GE(seen.size(), 20u);
}

// Every default is accepted by its own field, and its text parses back to the same value.
TEST(RequestTableTest, EveryDefaultIsValidAndRoundTripsThroughItsText) {
  const PlanParameters defaults;
  for (const RequestField& f : request_fields()) {
    EXPECT_EQ(check_field_value(f, f.default_value), f.default_value) << f.name;
    EXPECT_EQ(f.get(defaults), f.default_value) << f.name;
    if (f.type == FieldType::kTuples) continue;  // "none": no tuple to parse
    EXPECT_EQ(parse_field_text(f, format_field_value(f.default_value)), f.default_value) << f.name;
  }
  EXPECT_NO_THROW(validate_plan_parameters(defaults));
}

TEST(RequestTableTest, FindsAFieldByNameFlagOrAlias) {
  EXPECT_EQ(find_request_field("mutation_probability"),
            find_request_field("--mutation-probability"));
  EXPECT_EQ(find_request_field("mutation"), find_request_field("mutation_probability"));
  EXPECT_EQ(find_request_field("half-angle"), find_request_field("friction_half_angle_deg"));
  EXPECT_EQ(find_request_field("no_such_field"), nullptr);
}

TEST(RequestTableTest, BadValuesAreRefusedNamingTheFieldAndTheRange) {
  EXPECT_EQ(error_of(field("seed"), "-1"), "seed: -1 is outside [0, 9223372036854775807]");
  EXPECT_EQ(error_of(field("population"), "ten"), "population: expected an integer, got 'ten'");
  EXPECT_EQ(error_of(field("friction_half_angle_deg"), "90"),
            "friction_half_angle_deg: 90 deg is outside (0, 90)");
  EXPECT_EQ(error_of(field("crossover_probability"), "nan"),
            "crossover_probability: expected a finite number, got 'nan'");
  EXPECT_EQ(error_of(field("exclude_halfspace"), "0,0,-1"),
            "exclude_halfspace: expected 4 numbers NX,NY,NZ,D, got 3");
  EXPECT_EQ(
      error_of(field("exclude_halfspace"), "0,0,x,1"),
      "exclude_halfspace: expected NX,NY,NZ,D (4 numbers separated by commas), got '0,0,x,1'");
  EXPECT_EQ(error_of(field("method"), "GA"), "(accepted)");
  EXPECT_EQ(std::get<std::string>(parse_field_text(field("method"), "GA")), "ga");
}

TEST(RequestTableTest, LimitsSetTogetherAreCheckedTogether) {
  PlanParameters parameters;
  set_field(parameters, field("max_span"), 0.5);
  set_field(parameters, field("min_separation"), 0.6);
  try {
    validate_plan_parameters(parameters);
    FAIL() << "min_separation above max_span was accepted";
  } catch (const FieldError& error) {
    EXPECT_EQ(error.field(), "min_separation");
    EXPECT_EQ(std::string(error.what()),
              "min_separation: 0.6 is above max_span 0.5: no two contacts could keep both");
  }
}

}  // namespace
}  // namespace graspga
