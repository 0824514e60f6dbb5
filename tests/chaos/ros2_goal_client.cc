// graspga-ros2-goal-client: the ROS 2 action protocol's client side as rclcpp over rmw_fastrtps
// speaks it (tests/server/ros2_action_client.h), for the fault-injection suite: waits for the
// action server as rclcpp's wait_for_action_server does (one server's endpoints, or --servers
// N), sends --goals goals at once with send_goal, and asks each one's result with get_result.
// Prints one line per goal: its acceptance, its status, and its best epsilon in full (for a
// comparison with graspga-offline on the same object, points and seed). Exit 0 if every goal
// succeeded, 1 otherwise, 2 on bad usage.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "tests/server/ros2_action_client.h"
#include "tests/server/test_goals.h"

namespace {

using namespace std::chrono_literals;
using graspga::testing::ros_wire::Uuid;

int usage(const char* why) {
  std::fprintf(stderr,
               "graspga-ros2-goal-client: %s\nusage: graspga-ros2-goal-client --domain N "
               "[--goals K] [--servers N] [--object NAME] [--points N] [--seed S] "
               "[--generations G] [--timeout S]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1, goals = 4, servers = 1, points = 300, generations = 200;
  std::uint64_t seed = 1;
  double timeout_s = 60;
  std::string object = "torus";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--domain") {
      domain = std::atoi(value.c_str());
    } else if (flag == "--goals") {
      goals = std::atoi(value.c_str());
    } else if (flag == "--servers") {
      servers = std::atoi(value.c_str());
    } else if (flag == "--object") {
      object = value;
    } else if (flag == "--points") {
      points = std::atoi(value.c_str());
    } else if (flag == "--seed") {
      seed = std::strtoull(value.c_str(), nullptr, 10);
    } else if (flag == "--generations") {
      generations = std::atoi(value.c_str());
    } else if (flag == "--timeout") {
      timeout_s = std::atof(value.c_str());
    } else {
      return usage(("unknown option " + flag).c_str());
    }
  }
  if (argc % 2 == 0) return usage("an option lacks its value");
  if (domain < 0 || goals < 1 || servers < 1) return usage("--domain is required; counts >= 1");
  const auto timeout = std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));

  graspga::PlanParameters parameters = graspga::testing::small_search(seed, 40, generations);
  parameters.feedback_every = 10;
  const auto loaded = graspga::testing::object(object, points, seed);
  const graspga::client::Goal goal = graspga::testing::goal_for(loaded, parameters);

  graspga::testing::Ros2ActionClient ros(domain);
  const auto start = std::chrono::steady_clock::now();
  if (!ros.wait_for_action_server(timeout, servers)) {
    std::fprintf(stderr, "graspga-ros2-goal-client: no action server within %.0f s\n", timeout_s);
    return 1;
  }
  std::printf(
      "action server found after %.0f ms\n",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  std::mt19937_64 random(std::random_device{}());
  std::vector<Uuid> ids;
  int failed = 0;
  for (int k = 0; k < goals; ++k) {
    Uuid id{};
    for (auto& byte : id) byte = static_cast<std::uint8_t>(random());
    ids.push_back(id);
    graspga::testing::ros_wire::SendGoalRequest request;
    request.goal_id().uuid(id);
    request.goal(goal);
    const auto reply = ros.send_goal(request, timeout);
    if (!reply || !reply->accepted()) {
      std::printf("goal %s %s\n", graspga::dds::to_string(id).c_str(),
                  reply ? "rejected" : "not answered");
      ++failed;
    }
  }
  for (const Uuid& id : ids) {
    const auto result = ros.get_result(id, timeout);
    if (!result) {
      std::printf("result %s none\n", graspga::dds::to_string(id).c_str());
      ++failed;
      continue;
    }
    const auto& grasps = result->result().grasps();
    std::printf("result %s status %d best_epsilon %.17g grasps %zu\n",
                graspga::dds::to_string(id).c_str(), result->status(),
                grasps.empty() ? 0.0 : grasps.front().epsilon(), grasps.size());
    failed += result->status() != graspga::dds::kStatusSucceeded;
  }
  std::printf("goals %d send_goal_replies %d failed %d\n", goals, ros.send_goal_replies(), failed);
  return failed == 0 ? 0 : 1;
}
