// The request-field table against the IDL: every member of the goal's parameter groups is a
// field of the table and every field that travels is a member, of a type that holds its range.
// Adding a member to idl/graspga.idl without a row in core/request/request_table.cc fails here.

#include "wire_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <set>

#include "protocol/goal_conversion.h"

namespace graspga::dds {
namespace {

const std::map<std::string, const generated::WireMember*>& members_by_path() {
  static const auto members = [] {
    std::map<std::string, const generated::WireMember*> by_path;
    for (const auto& member : generated::kWireMembers) by_path[member.path] = &member;
    return by_path;
  }();
  return members;
}

TEST(WireFieldsTest, EveryWireMemberOfTheIdlIsATableField) {
  std::set<std::string> table;
  for (const RequestField& field : request_fields()) table.insert(field.wire);
  for (const auto& member : generated::kWireMembers) {
    EXPECT_TRUE(table.count(member.path))
        << "idl/graspga.idl has " << member.path << " (" << member.idl_type
        << "), which no row of the request-field table (core/request/request_table.cc) names";
  }
}

TEST(WireFieldsTest, EveryTableFieldThatTravelsIsAnIdlMemberOfAFittingType) {
  const std::map<std::string, std::pair<double, double>> integer_ranges = {
      {"int8", {-128.0, 127.0}},
      {"uint8", {0.0, 255.0}},
      {"int16", {-32768.0, 32767.0}},
      {"uint16", {0.0, 65535.0}},
      {"int32", {-2147483648.0, 2147483647.0}},
      {"uint32", {0.0, 4294967295.0}},
      {"int64", {-9.3e18, 9.3e18}},
      {"uint64", {0.0, 1.9e19}}};
  for (const RequestField& field : request_fields()) {
    if (field.wire.empty()) continue;
    const auto member = members_by_path().find(field.wire);
    ASSERT_NE(member, members_by_path().end())
        << "request field " << field.name << " names wire member " << field.wire
        << ", which idl/graspga.idl does not have";
    const std::string type = member->second->idl_type;
    switch (field.type) {
      case FieldType::kChoice:
        EXPECT_EQ(type, "string") << field.name;
        break;
      case FieldType::kReal:
        EXPECT_TRUE(type == "double" || type == "float") << field.name << ": " << type;
        break;
      case FieldType::kInteger: {
        const auto range = integer_ranges.find(type);
        ASSERT_NE(range, integer_ranges.end()) << field.name << ": " << type;
        EXPECT_GE(static_cast<double>(std::get<std::int64_t>(field.min)), range->second.first)
            << field.name;
        EXPECT_LE(static_cast<double>(std::get<std::int64_t>(field.max)), range->second.second)
            << field.name;
        break;
      }
    }
  }
  EXPECT_EQ(wire_parameter_paths().size(), generated::kWireMembers.size());
}

TEST(WireFieldsTest, DefaultsOfTheTableAreTheCoresOwn) {
  // The core's structs keep the paper's defaults for direct use; requests take the table's.
  // They agree except for threads (the core evaluates on one thread unless asked).
  PlanParameters from_table;
  from_table.search.threads = SearchParameters{}.threads;
  PlanParameters core;
  core.search = SearchParameters{};
  core.contact_model = ContactModel{};
  for (const RequestField& field : request_fields()) {
    EXPECT_EQ(field.get(from_table), field.get(core)) << field.name;
  }
}

TEST(WireFieldsTest, FieldsCheckValuesAndNameThemselves) {
  const RequestField& population = *find_request_field("population");
  EXPECT_EQ(find_request_field("--crossover"), find_request_field("crossover_probability"));
  EXPECT_EQ(find_request_field("half-angle")->name, "friction_half_angle_deg");
  EXPECT_EQ(find_request_field("nonsense"), nullptr);
  EXPECT_EQ(check_field_value(population, std::int64_t{2}), FieldValue(std::int64_t{2}));
  EXPECT_THAT([&] { check_field_value(population, 2.5); },
              ::testing::ThrowsMessage<FieldError>(
                  ::testing::StrEq("population: expected an integer, got 2.5")));
  EXPECT_THAT([&] { check_field_value(population, std::string("many")); },
              ::testing::ThrowsMessage<FieldError>(
                  ::testing::StrEq("population: expected an integer, got many")));
  const RequestField& metric = *find_request_field("metric");
  EXPECT_EQ(check_field_value(metric, std::string("linf")), FieldValue(std::string("Linf")));
  const RequestField& angle = *find_request_field("friction_half_angle_deg");
  EXPECT_EQ(check_field_value(angle, std::int64_t{10}), FieldValue(10.0));
  EXPECT_THAT([&] { check_field_value(angle, std::numeric_limits<double>::infinity()); },
              ::testing::ThrowsMessage<FieldError>(::testing::HasSubstr("finite")));
  EXPECT_EQ(format_field_value(0.48), "0.48");
  EXPECT_EQ(format_field_value(1e9), "1000000000");
  EXPECT_EQ(format_field_value(1e-7), "1e-07");
  EXPECT_EQ(angle.range_text(), "(0, 90)");
  EXPECT_EQ(angle.flag(), "--friction-half-angle-deg");
}

}  // namespace
}  // namespace graspga::dds
