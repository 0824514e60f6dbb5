#include "server/server_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace graspga::dds {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

ServerOptions parse(std::vector<std::string> arguments) {
  bool help = false;
  return parse_server_options(arguments, help);
}

void expect_usage_error(std::vector<std::string> arguments, const std::string& message) {
  EXPECT_THAT([&] { parse(arguments); }, ThrowsMessage<UsageError>(HasSubstr(message)));
}

TEST(ServerOptionsTest, DefaultsAndEveryOption) {
  const ServerOptions defaults = parse({});
  EXPECT_EQ(defaults.action_name, kDefaultActionName);
  EXPECT_GE(defaults.workers, 1);
  EXPECT_EQ(defaults.max_queued, 16u);
  EXPECT_EQ(defaults.result_expiry_s, 600.0);
  EXPECT_EQ(defaults.max_results, 10000u);
  const ServerOptions o =
      parse({"--domain", "7", "--action-name=robot/grasps", "--profile", "p.xml", "--workers", "3",
             "--max-queued", "0", "--max-points=1000", "--result-expiry", "5", "--max-results",
             "50", "--evaluator", "qhull", "--health-file", "/tmp/h"});
  EXPECT_EQ(o.domain, 7);
  EXPECT_EQ(o.action_name, "robot/grasps");
  EXPECT_EQ(o.profile_file, "p.xml");
  EXPECT_EQ(o.workers, 3);
  EXPECT_EQ(o.max_queued, 0u);
  EXPECT_EQ(o.limits.max_points, 1000u);
  EXPECT_EQ(o.result_expiry_s, 5.0);
  EXPECT_EQ(o.max_results, 50u);
  EXPECT_EQ(o.evaluator, EvaluatorKind::kQhull);
  EXPECT_EQ(o.health_file, "/tmp/h");
  bool help = false;
  parse_server_options({"-h"}, help);
  EXPECT_TRUE(help);
  EXPECT_THAT(server_usage(), HasSubstr("--max-queued N"));
}

TEST(ServerOptionsTest, Ros2Options) {
  const ServerOptions defaults = parse({});
  EXPECT_TRUE(defaults.ros);
  EXPECT_EQ(defaults.ros_graph, RosGraphLayout::kJazzy);
  EXPECT_EQ(defaults.ros_node_namespace, "/");
  EXPECT_EQ(defaults.ros_node_name, "graspga_server");
  const ServerOptions o = parse({"--ros-distro", "humble", "--ros-node", "robot/arm/grasps"});
  EXPECT_EQ(o.ros_graph, RosGraphLayout::kHumble);
  EXPECT_EQ(o.ros_node_namespace, "/robot/arm");
  EXPECT_EQ(o.ros_node_name, "grasps");
  const ServerOptions top = parse({"--ros-node", "/planner", "--no-ros"});
  EXPECT_EQ(top.ros_node_namespace, "/");
  EXPECT_EQ(top.ros_node_name, "planner");
  EXPECT_FALSE(top.ros);
  expect_usage_error({"--ros-distro", "foxy"},
                     "--ros-distro: ROS 2 distribution 'foxy' is not one of humble, iron, jazzy, "
                     "kilted, rolling");
  for (const std::string bad : {"", "/", "a//b", "1node", "a/b-c", "ns/"}) {
    expect_usage_error({"--ros-node", bad}, "--ros-node: '" + bad +
                                                "' is not a ROS 2 node name ([/namespace/]name "
                                                "of letters, digits and '_')");
  }
}

TEST(ServerOptionsTest, BadArgumentsNameTheArgument) {
  expect_usage_error({"--frobnicate", "1"}, "unknown argument '--frobnicate'");
  expect_usage_error({"--workers"}, "--workers: missing value");
  expect_usage_error({"--workers", "0"}, "--workers: 0 is outside [1, 1024]");
  expect_usage_error({"--domain", "233"}, "--domain: ");
  expect_usage_error({"--domain", "x"}, "--domain: ");
  expect_usage_error({"--action-name", "/bad"}, "--action-name: ");
  expect_usage_error({"--evaluator", "exact"}, "--evaluator: unknown evaluator 'exact'");
  expect_usage_error({"--result-expiry", "-1"}, "--result-expiry: -1 is outside");
  expect_usage_error({"--max-results", "many"}, "--max-results: ");
  expect_usage_error({"--max-results", "0"}, "--max-results: 0 is outside [1, 100000000]");
  // Request fields come with each goal, not on the server's command line.
  expect_usage_error({"--population", "10"}, "unknown argument '--population'");
}

}  // namespace
}  // namespace graspga::dds
