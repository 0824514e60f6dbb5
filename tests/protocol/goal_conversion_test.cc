#include "protocol/goal_conversion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "protocol/action_topics.h"

namespace graspga::dds {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

wire_action::PlanGrasps_Goal_ valid_goal(int points = 10) {
  Eigen::Matrix3Xd positions = Eigen::Matrix3Xd::Random(3, points);
  Eigen::Matrix3Xd normals = -positions.colwise().normalized();
  return make_goal("blob", "test", positions, normals, PlanParameters{});
}

void expect_rejected(const wire_action::PlanGrasps_Goal_& goal, const std::string& reason,
                     GoalLimits limits = {}) {
  EXPECT_THAT([&] { to_plan_request(goal, limits); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(reason)));
}

TEST(GoalConversionTest, ValidGoalRoundTrips) {
  const auto goal = valid_goal();
  const PlanRequest request = to_plan_request(goal, {});
  EXPECT_EQ(request.object_name, "blob");
  EXPECT_EQ(request.points.size(), 10);
  EXPECT_TRUE(request.normals_given);
  EXPECT_EQ(Eigen::Map<const Eigen::Matrix3Xd>(goal.target().positions().data(), 3, 10),
            request.points.positions);
  EXPECT_EQ(request.parameters.search.population, 100);
  EXPECT_EQ(request.parameters.contact_model.cone_edges, 8);
  EXPECT_EQ(request.parameters.top_k, 20);
}

TEST(GoalConversionTest, EveryWireFieldRoundTripsAndEmptyStringsTakeDefaults) {
  PlanParameters sent;
  sent.search.method = SearchMethod::kExplore;
  sent.search.seed = 9223372036854775807ull;
  sent.search.population = 1'000'000;
  sent.search.crossover_probability = 0.1;
  sent.search.selection = SelectionScheme::kTournament;
  sent.search.mutation = MutationScheme::kPerGene;
  sent.contact_model.friction_half_angle_deg = 89.5;
  sent.contact_model.metric = QualityMetric::kLinf;
  sent.top_k = 0;  // numbers are taken as sent: no grasps asked for
  sent.feedback_every = 7;
  sent.time_limit_s = 2.5;
  auto goal = valid_goal();
  write_parameters(sent, goal);
  EXPECT_EQ(goal.search().mutation_scheme(), "gene");
  const PlanParameters got = to_plan_request(goal, {}).parameters;
  for (const RequestField& field : request_fields()) {
    if (field.wire.empty()) continue;
    EXPECT_EQ(field.get(got), field.get(sent)) << field.name;
  }
  goal.search().method("");
  goal.search().mutation_scheme("");
  goal.contact_model().metric("");
  const PlanParameters defaults = parameters_from_goal(goal);
  EXPECT_EQ(defaults.search.method, SearchMethod::kGeneticAlgorithm);
  EXPECT_EQ(defaults.search.mutation, MutationScheme::kGAlib);
  EXPECT_EQ(defaults.contact_model.metric, QualityMetric::kL1);
  goal.search().method("EXPLORE");  // choices match ignoring case
  EXPECT_EQ(parameters_from_goal(goal).search.method, SearchMethod::kExplore);
}

TEST(GoalConversionTest, EmptyNormalsAskForEstimation) {
  auto goal = valid_goal();
  goal.target().normals().clear();
  const PlanRequest request = to_plan_request(goal, {});
  EXPECT_FALSE(request.normals_given);
  EXPECT_EQ(request.points.normals.cols(), 0);
}

TEST(GoalConversionTest, EveryBadGoalIsRejectedWithItsReason) {
  auto goal = valid_goal(3);
  expect_rejected(goal, "object 'blob': has 3 points; a 4-finger grasp needs at least 4");
  goal = valid_goal();
  goal.target().positions().push_back(1.0);
  expect_rejected(goal, "positions hold 31 numbers, not a multiple of 3");
  goal = valid_goal();
  goal.target().positions()[4] = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(goal, "position of point 1 is not finite");
  goal = valid_goal();
  goal.target().positions()[7] = std::numeric_limits<double>::infinity();
  expect_rejected(goal, "position of point 2 is not finite");
  goal = valid_goal();
  std::copy_n(goal.target().positions().begin() + 3, 3, goal.target().positions().begin() + 15);
  expect_rejected(goal, "point 5 duplicates point 1 at");
  goal = valid_goal();
  goal.target().normals().resize(27);
  expect_rejected(goal, "has 9 normals for 10 points");
  goal = valid_goal();
  goal.target().normals()[3] = goal.target().normals()[4] = goal.target().normals()[5] = 0.0;
  expect_rejected(goal, "normal of point 1 is zero");
  goal = valid_goal(20);
  GoalLimits small;
  small.max_points = 10;
  expect_rejected(goal, "has 20 points, more than the server's limit of 10 (--max-points)", small);
  goal = valid_goal();
  goal.search().population(1);
  expect_rejected(goal, "population: 1 is outside [2, 1000000]");
  goal = valid_goal();
  goal.search().generations(0);
  expect_rejected(goal, "generations: 0 is outside [1, 1000000]");
  goal = valid_goal();
  goal.search().crossover_probability(1.1);
  expect_rejected(goal, "crossover_probability: 1.1 is outside [0, 1]");
  goal = valid_goal();
  goal.search().mutation_probability(-0.5);
  expect_rejected(goal, "mutation_probability: -0.5 is outside [0, 1]");
  goal = valid_goal();
  goal.search().mutation_probability(std::numeric_limits<double>::quiet_NaN());
  expect_rejected(goal, "mutation_probability: expected a finite number, got nan");
  goal = valid_goal();
  goal.contact_model().friction_half_angle_deg(0.0);
  expect_rejected(goal, "friction_half_angle_deg: 0 deg is outside (0, 90)");
  goal.contact_model().friction_half_angle_deg(90.0);
  expect_rejected(goal, "friction_half_angle_deg: 90 deg is outside (0, 90)");
  goal = valid_goal();
  goal.contact_model().cone_edges(2);
  expect_rejected(goal, "cone_edges: 2 is outside [3, 64]");
  goal = valid_goal();
  goal.contact_model().metric("L2");
  expect_rejected(goal, "metric: unknown value 'L2' (expected L1 or Linf)");
  goal = valid_goal();
  goal.search().method("anneal");
  expect_rejected(goal, "method: unknown value 'anneal' (expected ga, random, explore or climb)");
  goal = valid_goal();
  goal.search().selection("roulette");
  expect_rejected(goal, "selection: unknown value 'roulette'");
  goal = valid_goal();
  goal.search().mutation_scheme("swap");
  expect_rejected(goal, "mutation_scheme: unknown value 'swap' (expected galib or gene)");
  goal = valid_goal();
  goal.search().feedback_every(0);
  expect_rejected(goal, "feedback_every: 0 is outside [1, 1000000]");
  goal = valid_goal();
  goal.search().time_limit_s(-1.0);
  expect_rejected(goal, "time_limit_s: -1 s is outside [0, 1000000000]");
  goal = valid_goal();
  goal.search().top_k(-1);
  expect_rejected(goal, "top_k: -1 is outside [0, 1000000]");
  goal = valid_goal();
  goal.search().seed(18446744073709551615ull);  // above every integer field's range
  expect_rejected(goal, "seed: expected an integer, got 1.8446744073709552e+19");
}

TEST(GoalConversionTest, UuidsFormatAndParse) {
  const Uuid a = make_uuid();
  const Uuid b = make_uuid();
  EXPECT_NE(a, b);
  EXPECT_EQ((a[6] & 0xF0), 0x40);
  const std::string text = to_string(a);
  EXPECT_EQ(text.size(), 36u);
  EXPECT_EQ(parse_uuid(text), a);
  EXPECT_TRUE(is_zero(Uuid{}));
  EXPECT_THAT([] { parse_uuid("not-a-uuid"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'not-a-uuid' is not a UUID")));
}

TEST(ActionTopicsTest, FollowRos2Naming) {
  const ActionTopics topics = action_topics("graspga/plan_grasps");
  EXPECT_EQ(topics.feedback, "rt/graspga/plan_grasps/_action/feedback");
  EXPECT_EQ(topics.status, "rt/graspga/plan_grasps/_action/status");
  EXPECT_EQ(topics.goal, "rt/graspga/plan_grasps/goal");
  EXPECT_EQ(topics.result, "rt/graspga/plan_grasps/result");
  EXPECT_THAT([] { action_topics("/bad name"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("action name '/bad name' is not a ROS 2 name")));
  EXPECT_THAT([] { parse_domain_id("300"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("domain id '300' is not an integer in [0, 232]")));
}

TEST(ActionTopicsTest, QosIsExplicitAndMatchesRos2Actions) {
  namespace f = eprosima::fastdds::dds;
  const auto feedback = writer_qos(TopicKind::kFeedback);
  EXPECT_EQ(feedback.reliability().kind, f::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(feedback.durability().kind, f::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(feedback.history().depth, 10);
  const auto status = reader_qos(TopicKind::kStatus);
  EXPECT_EQ(status.reliability().kind, f::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(status.durability().kind, f::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(status.history().kind, f::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(status.history().depth, 1);
  const auto result = reader_qos(TopicKind::kResult);
  EXPECT_EQ(result.durability().kind, f::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(result.resource_limits().max_instances, 0);  // unlimited goals, not Fast DDS's 10
}

}  // namespace
}  // namespace graspga::dds
