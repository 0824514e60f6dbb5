#include "viz/viz_recording.h"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "geometry_msgsPubSubTypes.h"
#include "graspgaPubSubTypes.h"
#include "hand/model/bundled_hands.h"
#include "protocol/action_topics.h"
#include "protocol/goal_conversion.h"
#include "sensor_msgsPubSubTypes.h"
#include "visualization_msgsPubSubTypes.h"
#include "viz/viz_messages.h"

namespace graspga::viz {

struct EmbeddedMsg {
  const char* type;
  const char* text;
};
extern const EmbeddedMsg kEmbeddedMsgs[];
extern const int kEmbeddedMsgCount;

namespace {

const std::string kCloudType = "sensor_msgs/msg/PointCloud2";
const std::string kMarkersType = "visualization_msgs/msg/MarkerArray";
const std::string kPosesType = "geometry_msgs/msg/PoseArray";
const std::string kFitnessType = "graspga_interfaces/msg/GenerationStats";

// The .msg text of pkg/msg/Name, or nullptr.
const char* embedded_text(const std::string& type) {
  for (int i = 0; i < kEmbeddedMsgCount; ++i) {
    if (type == kEmbeddedMsgs[i].type) return kEmbeddedMsgs[i].text;
  }
  return nullptr;
}

const std::set<std::string> kPrimitives = {"bool",   "byte",    "char",    "int8",   "uint8",
                                           "int16",  "uint16",  "int32",   "uint32", "int64",
                                           "uint64", "float32", "float64", "string", "wstring"};

// The message types a .msg text's fields use, in order, as pkg/msg/Name.
std::vector<std::string> used_types(const std::string& text, const std::string& package) {
  std::vector<std::string> types;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string type, name;
    if (!(words >> type >> name) || name.find('=') != std::string::npos) continue;
    std::string rest;
    std::getline(words, rest);
    if (rest.find_first_not_of(' ') != std::string::npos &&
        rest[rest.find_first_not_of(' ')] == '=')
      continue;  // a constant "TYPE NAME = VALUE"
    type = type.substr(0, type.find('['));
    type = type.substr(0, type.find("<="));
    if (kPrimitives.count(type)) continue;
    const auto slash = type.find('/');
    types.push_back(slash == std::string::npos
                        ? package + "/msg/" + type
                        : type.substr(0, slash) + "/msg/" + type.substr(slash + 1));
  }
  return types;
}

void append_dependencies(const std::string& type, std::set<std::string>& seen, std::string& out) {
  const std::string text = embedded_text(type);
  for (const std::string& used : used_types(text, type.substr(0, type.find('/')))) {
    if (!seen.insert(used).second) continue;
    const char* used_text = embedded_text(used);
    if (!used_text) throw std::logic_error("no embedded .msg for " + used + ", used by " + type);
    const std::string name =
        used.substr(0, used.find('/')) + "/" + used.substr(used.rfind('/') + 1);
    out += std::string(80, '=') + "\nMSG: " + name + "\n" + used_text;
    if (!out.empty() && out.back() != '\n') out += '\n';
    append_dependencies(used, seen, out);
  }
}

// A message as ROS 2 serializes it: CDR with its 4-byte encapsulation header.
template <class PubSub, class Message>
std::vector<std::uint8_t> to_cdr(const Message& message) {
  PubSub type;
  auto* data = const_cast<Message*>(&message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("CDR serialization failed");
  return {payload.data, payload.data + payload.length};
}

std::string ros_name(const std::string& dds_topic) {
  return dds_topic.substr(2);
}  // "rt/a" -> "/a"

Stamp stamp_of(std::int64_t ns) {
  Stamp stamp;
  stamp.sec(static_cast<std::int32_t>(ns / 1000000000));
  stamp.nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  return stamp;
}

}  // namespace

const std::vector<std::string>& viz_types() {
  static const std::vector<std::string> types = {kCloudType, kMarkersType, kPosesType,
                                                 kFitnessType};
  return types;
}

std::string ros2msg_schema(const std::string& type) {
  const char* text = embedded_text(type);
  if (!text) throw std::invalid_argument("no ros2msg schema for '" + type + "'");
  std::string schema = text;
  if (!schema.empty() && schema.back() != '\n') schema += '\n';
  std::set<std::string> seen;
  append_dependencies(type, seen, schema);
  return schema;
}

std::vector<VizMessage> recorded_run_messages(const RunRecord& record, const PointSet& points,
                                              const std::string& goal, std::int64_t start_ns,
                                              const std::string& action_name) {
  if (record.num_points != 0 && record.num_points != points.size())
    throw std::invalid_argument("the record is of " + std::to_string(record.num_points) +
                                " points, not of the " + std::to_string(points.size()) + " given");
  const dds::ActionTopics topics = dds::action_topics(action_name);
  VizFrame frame;
  frame.frame_id = record.parameters.frame_id.empty() ? "object" : record.parameters.frame_id;
  frame.metres_per_unit = metres_per_unit(record.parameters.unit);
  frame.object_size = record.frame.torque_scale;
  const ContactModel& model = record.parameters.contact_model;
  std::vector<VizMessage> messages;
  auto add = [&](const std::string& topic, const std::string& type, std::int64_t at,
                 std::vector<std::uint8_t> cdr) {
    messages.push_back({ros_name(topic), type, at, std::move(cdr)});
  };
  frame.stamp = stamp_of(start_ns);
  add(topics.viz_cloud, kCloudType, start_ns,
      to_cdr<sensor_msgs::msg::dds_::PointCloud2_PubSubType>(point_cloud(points, frame)));
  const std::size_t count = record.generations.size();
  const double elapsed_s = record.elapsed_s > 0.0 ? record.elapsed_s : 0.01 * count;
  for (std::size_t g = 0; g < count; ++g) {
    const GenerationReport& report = record.generations[g];
    const auto at = start_ns + static_cast<std::int64_t>(elapsed_s * 1e9 * (g + 1) / count);
    frame.stamp = stamp_of(at);
    for (int index : report.best_grasp) {
      if (index < 0 || index >= points.size())
        throw std::invalid_argument("generations[" + std::to_string(g) + "].best_grasp: index " +
                                    std::to_string(index) + " is not one of the " +
                                    std::to_string(points.size()) + " points");
    }
    if (report.best_grasp.size() >= 3) {
      try {
        const GraspRecord best = grasp_record(points, report.best_grasp, report.best_epsilon);
        add(topics.viz_markers, kMarkersType, at,
            to_cdr<visualization_msgs::msg::dds_::MarkerArray_PubSubType>(
                progress_markers(goal, best, report.generation, model, frame)));
      } catch (const std::invalid_argument&) {
        // Contacts that all coincide have no pose: the generation gets its stats only.
      }
    }
    add(topics.viz_fitness, kFitnessType, at,
        to_cdr<graspga_interfaces::msg::dds_::GenerationStats_PubSubType>(
            dds::to_wire_stats(report)));
  }
  const std::int64_t end_ns = start_ns + static_cast<std::int64_t>(elapsed_s * 1e9) + 1;
  frame.stamp = stamp_of(end_ns);
  const hand::HandModel* hand = nullptr;
  if (!record.grasps.empty() && record.grasps[0].hand) {
    try {
      hand = &hand::bundled_hand(record.grasps[0].hand->hand);
    } catch (const hand::HandModelError&) {
      hand = nullptr;  // a user's hand file: the record does not hold its geometry
    }
  }
  add(topics.viz_markers, kMarkersType, end_ns,
      to_cdr<visualization_msgs::msg::dds_::MarkerArray_PubSubType>(
          result_markers(goal, record.grasps, VizMode::kAll, model, hand, frame)));
  add(topics.viz_poses, kPosesType, end_ns,
      to_cdr<geometry_msgs::msg::dds_::PoseArray_PubSubType>(
          result_poses(record.grasps, VizMode::kAll, frame)));
  return messages;
}

}  // namespace graspga::viz
