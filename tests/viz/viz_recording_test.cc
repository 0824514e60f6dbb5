#include "viz/viz_recording.h"

#include <gtest/gtest.h>

#include "core/request/run_record.h"
#include "visualization_msgsPubSubTypes.h"
#include "viz/viz_messages.h"

namespace graspga::viz {
namespace {

std::size_t occurrences(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

TEST(Ros2msgSchema, IsTheMsgThenEachMessageItUsesOnce) {
  const std::string schema = ros2msg_schema("visualization_msgs/msg/MarkerArray");
  EXPECT_EQ(schema.rfind("Marker[] markers\n", 0), 0u);
  for (const char* used :
       {"visualization_msgs/Marker", "std_msgs/Header", "builtin_interfaces/Time",
        "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
        "geometry_msgs/Vector3", "std_msgs/ColorRGBA", "builtin_interfaces/Duration",
        "sensor_msgs/CompressedImage", "visualization_msgs/UVCoordinate",
        "visualization_msgs/MeshFile"}) {
    EXPECT_EQ(occurrences(schema, std::string("\nMSG: ") + used + "\n"), 1u) << used;
  }
  EXPECT_EQ(occurrences(schema, std::string(80, '=') + "\nMSG: "), 12u);
  EXPECT_EQ(occurrences(ros2msg_schema("graspga_interfaces/msg/GenerationStats"), "MSG: "), 0u);
  for (const std::string& type : viz_types()) EXPECT_FALSE(ros2msg_schema(type).empty());
  try {
    ros2msg_schema("std_msgs/msg/String");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "no ros2msg schema for 'std_msgs/msg/String'");
  }
}

PointSet square_points() {
  PointSet points;
  points.positions = Eigen::Matrix3Xd(3, 5);
  points.positions << 1, -1, 0, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, 0, 1;
  points.normals = -points.positions;
  return points;
}

RunRecord small_record() {
  RunRecord record;
  record.num_points = 5;
  record.elapsed_s = 2.0;
  record.frame.torque_scale = 1.0;
  for (int g = 0; g < 4; ++g) {
    GenerationReport report;
    report.generation = g;
    report.best_grasp = Grasp({0, 1, 2, 4});
    report.best_epsilon = 0.01 * g;
    record.generations.push_back(report);
  }
  record.grasps.push_back(grasp_record(square_points(), Grasp({0, 1, 2, 4}), 0.03));
  return record;
}

TEST(RecordedRunMessages, CloudThenEachGenerationThenTheResultInTimeOrder) {
  const auto messages = recorded_run_messages(small_record(), square_points(), "run-7",
                                              1'000'000'000'000, "graspga/plan_grasps");
  ASSERT_EQ(messages.size(), 1u + 4u * 2u + 2u);
  EXPECT_EQ(messages[0].topic, "/graspga/plan_grasps/viz/cloud");
  EXPECT_EQ(messages[0].log_time_ns, 1'000'000'000'000);
  EXPECT_EQ(messages[1].type, "visualization_msgs/msg/MarkerArray");
  EXPECT_EQ(messages[2].topic, "/graspga/plan_grasps/viz/fitness");
  EXPECT_EQ(messages[2].log_time_ns, 1'000'000'000'000 + 500'000'000);  // 2 s over 4 generations
  EXPECT_EQ(messages.back().topic, "/graspga/plan_grasps/viz/poses");
  for (std::size_t i = 1; i < messages.size(); ++i)
    EXPECT_LE(messages[i - 1].log_time_ns, messages[i].log_time_ns);
  // The payload is ROS 2's: CDR little-endian with its encapsulation header, which reads back.
  const auto& result = messages[messages.size() - 2];
  ASSERT_GE(result.cdr.size(), 4u);
  EXPECT_EQ(result.cdr[0], 0);
  EXPECT_EQ(result.cdr[1], 1);
  visualization_msgs::msg::dds_::MarkerArray_PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      static_cast<std::uint32_t>(result.cdr.size()));
  std::copy(result.cdr.begin(), result.cdr.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(result.cdr.size());
  MarkerArray markers;
  ASSERT_TRUE(type.deserialize(&payload, &markers));
  ASSERT_EQ(markers.markers().size(), 4u);
  EXPECT_EQ(markers.markers()[0].ns(), "graspga/run-7/best");
  EXPECT_EQ(markers.markers()[3].text(), "#1 eps 0.03");
  EXPECT_EQ(markers.markers()[0].header().stamp().sec(), 1002);
}

TEST(RecordedRunMessages, AGenerationIndexingBeyondThePointsIsNamed) {
  RunRecord record = small_record();
  record.generations[2].best_grasp = Grasp({0, 1, 2, 9});
  try {
    recorded_run_messages(record, square_points(), "g", 0, "graspga/plan_grasps");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "generations[2].best_grasp: index 9 is not one of the 5 points");
  }
  record.num_points = 6;
  try {
    recorded_run_messages(record, square_points(), "g", 0, "graspga/plan_grasps");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "the record is of 6 points, not of the 5 given");
  }
}

}  // namespace
}  // namespace graspga::viz
