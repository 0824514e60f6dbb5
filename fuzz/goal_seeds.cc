// Writes the seed corpus of goal_conversion_fuzzer: real serialized samples, as the wire carries
// them (the first byte picks the kind, as the fuzzer reads it).
//   build-fuzz/bin/goal_seeds fuzz/corpus/goal_conversion_fuzzer
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <fstream>
#include <iostream>
#include <string>

#include "core/common/random.h"
#include "core/geometry/shapes.h"
#include "core/geometry/triangle_mesh.h"
#include "graspgaPubSubTypes.h"
#include "protocol/goal_conversion.h"

namespace {

namespace action = graspga_interfaces::action::dds_;

template <typename PubSubType, typename Sample>
void write_seed(const std::string& path, std::uint8_t kind, Sample& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("cannot serialize " + path);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.put(static_cast<char>(kind));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
  std::cout << path << ": " << payload.length + 1 << " bytes\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: goal_seeds OUT_DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  graspga::Random rng(7);
  const graspga::PointSet points =
      graspga::sample_surface(graspga::make_torus(), 12, rng, "torus").points;
  graspga::PlanParameters parameters;
  parameters.search.population = 10;

  action::PlanGrasps_SendGoal_Request_ request;
  request.goal(graspga::dds::make_goal("torus", "builtin:torus", points.positions, points.normals,
                                       parameters));
  write_seed<action::PlanGrasps_SendGoal_Request_PubSubType>(dir + "/goal_with_normals", 0,
                                                             request);
  request.goal(graspga::dds::make_goal("torus", "builtin:torus", points.positions,
                                       Eigen::Matrix3Xd(3, 0), parameters));
  write_seed<action::PlanGrasps_SendGoal_Request_PubSubType>(dir + "/goal_without_normals", 0,
                                                             request);

  action::PlanGrasps_ResultMessage_ result;
  graspga::GraspRecord grasp = graspga::grasp_record(points, {0, 3, 6, 9}, 0.01);
  result.result().grasps().push_back(graspga::dds::to_wire_grasp(grasp));
  graspga::GenerationReport report;
  report.generation = 1;
  report.evaluations = 10;
  report.best_grasp = {0, 3, 6, 9};
  report.best_epsilon = 0.01;
  result.result().generations().push_back(graspga::dds::to_wire_stats(report));
  write_seed<action::PlanGrasps_ResultMessage_PubSubType>(dir + "/result", 1, result);

  action::PlanGrasps_FeedbackMessage_ feedback;
  feedback.feedback(graspga::dds::make_feedback(report, points, 0.5));
  write_seed<action::PlanGrasps_FeedbackMessage_PubSubType>(dir + "/feedback", 2, feedback);
  return 0;
}
