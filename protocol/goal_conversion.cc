#include "protocol/goal_conversion.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "wire_fields.h"

namespace graspga::dds {

namespace {

[[noreturn]] void reject(const std::string& reason) { throw std::invalid_argument(reason); }

Eigen::Matrix3Xd matrix_from_flat(const std::vector<double>& flat) {
  return Eigen::Map<const Eigen::Matrix3Xd>(flat.data(), 3,
                                            static_cast<Eigen::Index>(flat.size() / 3));
}

std::vector<double> flat_from_matrix(const Eigen::Matrix3Xd& m) {
  return std::vector<double>(m.data(), m.data() + m.size());
}

using generated::kWireMembers;
using generated::WireMember;

/// The generated accessor of each table field that travels, by field.
const std::vector<std::pair<const RequestField*, const WireMember*>>& wire_fields() {
  static const auto fields = [] {
    std::map<std::string, const WireMember*> by_path;
    for (const WireMember& member : kWireMembers) by_path[member.path] = &member;
    std::vector<std::pair<const RequestField*, const WireMember*>> pairs;
    for (const RequestField& field : request_fields()) {
      if (field.wire.empty()) continue;
      const auto member = by_path.find(field.wire);
      if (member == by_path.end()) {
        throw std::logic_error("request field '" + field.name + "' names wire member '" +
                               field.wire + "', which idl/graspga.idl does not have");
      }
      pairs.emplace_back(&field, member->second);
    }
    return pairs;
  }();
  return fields;
}

}  // namespace

std::vector<std::string> wire_parameter_paths() {
  std::vector<std::string> paths;
  for (const WireMember& member : kWireMembers) paths.emplace_back(member.path);
  return paths;
}

/// A tuples field's numbers, flat on the wire, as tuples of its arity.
static FieldValue tuples_from_flat(const RequestField& field, const std::vector<double>& flat) {
  const auto arity = static_cast<std::size_t>(field.arity);
  if (flat.size() % arity != 0) {
    throw FieldError(field.name, std::to_string(flat.size()) + " numbers, not a multiple of " +
                                     std::to_string(arity) + " (" + field.syntax + " each)");
  }
  RealTuples tuples;
  for (std::size_t i = 0; i < flat.size(); i += arity) {
    tuples.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(i),
                        flat.begin() + static_cast<std::ptrdiff_t>(i + arity));
  }
  return tuples;
}

PlanParameters parameters_from_goal(const wire_action::PlanGrasps_Goal_& goal) {
  PlanParameters parameters;
  for (const auto& [field, member] : wire_fields()) {
    FieldValue value = member->get(goal);
    const auto* text = std::get_if<std::string>(&value);
    if (text != nullptr && text->empty()) continue;  // the default
    if (field->type == FieldType::kTuples) {
      value = tuples_from_flat(*field, std::get<RealTuples>(value).front());
    }
    set_field(parameters, *field, std::move(value));
  }
  validate_plan_parameters(parameters);  // the limits set together
  return parameters;
}

void write_parameters(const PlanParameters& parameters, wire_action::PlanGrasps_Goal_& goal) {
  for (const auto& [field, member] : wire_fields()) {
    FieldValue value = field->get(parameters);
    if (field->type == FieldType::kTuples) {  // flat on the wire
      std::vector<double> flat;
      for (const auto& tuple : std::get<RealTuples>(value)) {
        flat.insert(flat.end(), tuple.begin(), tuple.end());
      }
      value = RealTuples{std::move(flat)};
    }
    member->set(goal, value);
  }
}

namespace {

// to_plan_request() of both kinds: `release`, when given, is goal.target(), whose point arrays
// are freed once copied.
PlanRequest convert_goal(const wire_action::PlanGrasps_Goal_& goal, const GoalLimits& limits,
                         wire::ObjectPoints_* release) {
  const wire::ObjectPoints_& object = goal.target();
  PlanRequest request;
  request.object_name = object.name().empty() ? "unnamed" : object.name();
  request.object_source = object.source().empty() ? "dds" : object.source();
  const std::string what = "object '" + request.object_name + "'";

  const auto& positions = object.positions();
  if (positions.size() % 3 != 0) {
    reject(what + ": positions hold " + std::to_string(positions.size()) +
           " numbers, not a multiple of 3 (x y z per point)");
  }
  const std::size_t count = positions.size() / 3;
  if (count > limits.max_points) {
    reject(what + ": has " + std::to_string(count) + " points, more than the server's limit of " +
           std::to_string(limits.max_points) + " (--max-points)");
  }
  request.points.positions = matrix_from_flat(positions);
  if (release != nullptr) std::vector<double>().swap(release->positions());
  validate_positions(request.points.positions, what);
  validate_distinct_positions(request.points.positions, what);

  const std::size_t normal_values = object.normals().size();
  if (normal_values == 0) {
    request.normals_given = false;
    request.points.normals.resize(3, 0);
  } else {
    if (normal_values != 3 * count) {
      reject(what + ": has " + std::to_string(normal_values / 3) + (normal_values % 3 ? "+" : "") +
             " normals for " + std::to_string(count) + " points");
    }
    Eigen::Matrix3Xd normals = matrix_from_flat(object.normals());
    if (release != nullptr) std::vector<double>().swap(release->normals());
    request.points.normals = normalized_normals(std::move(normals), what);
  }

  request.parameters = parameters_from_goal(goal);
  return request;
}

}  // namespace

PlanRequest to_plan_request(const wire_action::PlanGrasps_Goal_& goal, const GoalLimits& limits) {
  return convert_goal(goal, limits, nullptr);
}

PlanRequest to_plan_request(wire_action::PlanGrasps_Goal_&& goal, const GoalLimits& limits) {
  return convert_goal(goal, limits, &goal.target());
}

wire_action::PlanGrasps_Goal_ make_goal(const std::string& object_name,
                                        const std::string& object_source,
                                        const Eigen::Matrix3Xd& positions,
                                        const Eigen::Matrix3Xd& normals,
                                        const PlanParameters& parameters) {
  return make_goal(object_name, object_source, flat_from_matrix(positions),
                   flat_from_matrix(normals), parameters);
}

wire_action::PlanGrasps_Goal_ make_goal(const std::string& object_name,
                                        const std::string& object_source,
                                        std::vector<double> positions, std::vector<double> normals,
                                        const PlanParameters& parameters) {
  wire_action::PlanGrasps_Goal_ goal;
  goal.target().name(object_name);
  goal.target().source(object_source);
  goal.target().positions(std::move(positions));
  goal.target().normals(std::move(normals));
  write_parameters(parameters, goal);
  return goal;
}

namespace {

void to_wire_pose(const GraspPose& pose, geometry_msgs::msg::dds_::Pose_& out) {
  out.position().x(pose.position.x());
  out.position().y(pose.position.y());
  out.position().z(pose.position.z());
  out.orientation().x(pose.orientation.x());
  out.orientation().y(pose.orientation.y());
  out.orientation().z(pose.orientation.z());
  out.orientation().w(pose.orientation.w());
}

GraspPose from_wire_pose(const geometry_msgs::msg::dds_::Pose_& pose) {
  const auto& p = pose.position();
  const auto& q = pose.orientation();
  return {Eigen::Vector3d(p.x(), p.y(), p.z()), Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())};
}

wire::HandConfiguration_ to_wire_hand(const HandConfiguration& hand) {
  wire::HandConfiguration_ out;
  out.hand(hand.hand);
  to_wire_pose(hand.palm, out.palm());
  out.joint_names(hand.joint_names);
  out.joint_positions(hand.joint_positions);
  out.pre_grasp_positions(hand.pre_grasp_positions);
  out.fingers(hand.fingers);
  for (const Eigen::Vector3d& tip : hand.tip_centres) {
    for (Eigen::Index k = 0; k < 3; ++k) out.tip_centres().push_back(tip[k]);
  }
  out.tip_distances(hand.tip_distances);
  out.clearance(hand.clearance);
  return out;
}

/// A wire hand of a grasp of D contacts. @throws std::invalid_argument for lists of other sizes.
HandConfiguration from_wire_hand(const wire::HandConfiguration_& hand, std::size_t d) {
  const std::size_t joints = hand.joint_names().size();
  if (hand.joint_positions().size() != joints || hand.pre_grasp_positions().size() != joints ||
      hand.fingers().size() != d || hand.tip_centres().size() != 3 * d ||
      hand.tip_distances().size() != d) {
    reject("the hand of a grasp of " + std::to_string(d) + " contacts has " +
           std::to_string(joints) + " joint names, " +
           std::to_string(hand.joint_positions().size()) + " positions, " +
           std::to_string(hand.pre_grasp_positions().size()) + " pre-grasp positions and " +
           std::to_string(hand.fingers().size()) + " fingers");
  }
  HandConfiguration out;
  out.hand = hand.hand();
  out.palm = from_wire_pose(hand.palm());
  out.joint_names = hand.joint_names();
  out.joint_positions = hand.joint_positions();
  out.pre_grasp_positions = hand.pre_grasp_positions();
  out.fingers = hand.fingers();
  for (std::size_t i = 0; i < d; ++i) {
    out.tip_centres.emplace_back(hand.tip_centres()[3 * i], hand.tip_centres()[3 * i + 1],
                                 hand.tip_centres()[3 * i + 2]);
  }
  out.tip_distances = hand.tip_distances();
  out.clearance = hand.clearance();
  return out;
}

}  // namespace

wire::Grasp_ to_wire_grasp(const GraspRecord& grasp) {
  wire::Grasp_ out;
  for (std::size_t i = 0; i < grasp.indices.size(); ++i) {
    out.indices().push_back(grasp.indices[i]);
    for (Eigen::Index k = 0; k < 3; ++k) {
      out.contacts().push_back(grasp.contacts[i][k]);
      out.normals().push_back(grasp.normals[i][k]);
    }
  }
  out.epsilon(grasp.epsilon);
  to_wire_pose(grasp.pose, out.pose());
  out.volume(grasp.measures.volume.value_or(0.0));
  out.robust_mean(grasp.measures.robust_mean.value_or(0.0));
  out.robust_p10(grasp.measures.robust_p10.value_or(0.0));
  if (grasp.hand) out.hand(to_wire_hand(*grasp.hand));
  return out;
}

namespace {

/// The D indices of a wire grasp. @throws std::invalid_argument unless 3 <= D <= 5.
Grasp grasp_from_wire(const std::vector<std::int32_t>& indices, const char* what) {
  if (indices.size() < static_cast<std::size_t>(kMinFingers) ||
      indices.size() > static_cast<std::size_t>(kMaxFingers)) {
    reject(std::string(what) + " has " + std::to_string(indices.size()) + " indices, not " +
           std::to_string(kMinFingers) + " to " + std::to_string(kMaxFingers));
  }
  Grasp out = Grasp::zeros(static_cast<int>(indices.size()));
  std::copy(indices.begin(), indices.end(), out.begin());
  return out;
}

}  // namespace

GraspRecord from_wire_grasp(const wire::Grasp_& grasp, const MeasureParameters& asked) {
  GraspRecord out;
  out.indices = grasp_from_wire(grasp.indices(), "a grasp");
  const std::size_t d = out.indices.size();
  if (grasp.contacts().size() != 3 * d || grasp.normals().size() != 3 * d) {
    reject("a grasp of " + std::to_string(d) + " indices has " +
           std::to_string(grasp.contacts().size()) + " contact and " +
           std::to_string(grasp.normals().size()) + " normal coordinates, not " +
           std::to_string(3 * d));
  }
  for (std::size_t i = 0; i < d; ++i) {
    out.contacts.emplace_back(grasp.contacts()[3 * i], grasp.contacts()[3 * i + 1],
                              grasp.contacts()[3 * i + 2]);
    out.normals.emplace_back(grasp.normals()[3 * i], grasp.normals()[3 * i + 1],
                             grasp.normals()[3 * i + 2]);
  }
  out.epsilon = grasp.epsilon();
  out.pose = from_wire_pose(grasp.pose());
  if (!grasp.hand().hand().empty()) out.hand = from_wire_hand(grasp.hand(), d);
  if (asked.wants_volume()) out.measures.volume = grasp.volume();
  if (asked.wants_robust()) {
    out.measures.robust_mean = grasp.robust_mean();
    out.measures.robust_p10 = grasp.robust_p10();
  }
  return out;
}

wire::GenerationStats_ to_wire_stats(const GenerationReport& report) {
  wire::GenerationStats_ stats;
  stats.generation(report.generation);
  stats.evaluations(report.evaluations);
  stats.best_epsilon(report.best_epsilon);
  stats.mean_fitness(report.mean_fitness);
  stats.unique_force_closure(static_cast<std::uint32_t>(report.unique_force_closure));
  stats.best_grasp(std::vector<std::int32_t>(report.best_grasp.begin(), report.best_grasp.end()));
  return stats;
}

GenerationReport from_wire_stats(const wire::GenerationStats_& stats) {
  GenerationReport report;
  report.generation = stats.generation();
  report.evaluations = stats.evaluations();
  report.best_epsilon = stats.best_epsilon();
  report.mean_fitness = stats.mean_fitness();
  report.unique_force_closure = stats.unique_force_closure();
  report.best_grasp = grasp_from_wire(stats.best_grasp(), "a generation's best grasp");
  return report;
}

wire_action::PlanGrasps_Feedback_ make_feedback(const GenerationReport& report,
                                                const PointSet& points, double elapsed_s) {
  wire_action::PlanGrasps_Feedback_ feedback;
  feedback.generation(report.generation);
  feedback.evaluations(report.evaluations);
  feedback.best_grasp(to_wire_grasp(grasp_record(points, report.best_grasp, report.best_epsilon)));
  feedback.best_epsilon(report.best_epsilon);
  feedback.mean_fitness(report.mean_fitness);
  feedback.unique_force_closure(static_cast<std::uint32_t>(report.unique_force_closure));
  feedback.elapsed_s(elapsed_s);
  return feedback;
}

GoalSummary summarize_goal(const wire_action::PlanGrasps_Goal_& goal) {
  GoalSummary summary;
  summary.object_name = goal.target().name();
  summary.object_source = goal.target().source();
  summary.num_points = static_cast<Eigen::Index>(goal.target().positions().size() / 3);
  summary.parameters = parameters_from_goal(goal);
  return summary;
}

std::vector<std::pair<const RequestField*, FieldValue>> goal_field_values(
    const wire_action::PlanGrasps_Goal_& goal) {
  std::vector<std::pair<const RequestField*, FieldValue>> values;
  for (const auto& [field, member] : wire_fields()) values.emplace_back(field, member->get(goal));
  return values;
}

RunRecord run_record_from_result(const GoalSummary& goal,
                                 const wire_action::PlanGrasps_Result_& result, bool stopped) {
  RunRecord record;
  record.object_name = goal.object_name;
  record.object_source = goal.object_source;
  record.num_points = goal.num_points;
  record.parameters = goal.parameters;
  record.frame.centroid =
      Eigen::Vector3d(result.centroid()[0], result.centroid()[1], result.centroid()[2]);
  record.frame.torque_scale = result.torque_scale();
  record.evaluations = result.evaluations();
  record.unique_force_closure = result.unique_force_closure();
  record.final_population_force_closure = result.final_population_force_closure();
  record.stopped = stopped;
  record.elapsed_s = result.elapsed_s();
  for (const auto& stats : result.generations())
    record.generations.push_back(from_wire_stats(stats));
  for (const auto& grasp : result.grasps())
    record.grasps.push_back(from_wire_grasp(grasp, goal.parameters.measures));
  // What the result says of itself wins over a goal this client knows nothing of.
  if (!record.grasps.empty())
    record.parameters.search.fingers = record.grasps.front().indices.fingers();
  if (!result.frame_id().empty()) {
    set_field(record.parameters, *find_request_field("frame_id"), result.frame_id());
  }
  if (!result.unit().empty())
    set_field(record.parameters, *find_request_field("unit"), result.unit());
  if (record.parameters.hand_name != "none") {
    record.hand_fits =
        HandFitCounts{record.parameters.hand_name, result.hand_tried(), result.hand_fitted()};
  }
  return record;
}

RunRecord run_record_from_result(const wire_action::PlanGrasps_Goal_& goal,
                                 const wire_action::PlanGrasps_Result_& result, bool stopped) {
  return run_record_from_result(summarize_goal(goal), result, stopped);
}

namespace {

/// 64-bit mixing over 8-byte words (a multiply-rotate hash): fast enough for a 48 MB object,
/// stable across runs and platforms of the same byte order.
class Digest {
 public:
  void add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, bytes + i, 8);
      mix(word);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, bytes + i, size - i);
    mix(tail ^ (static_cast<std::uint64_t>(size) << 56));
  }
  void add(const std::string& text) { add(text.data(), text.size()); }
  template <typename Struct>
  void add_serialized(const Struct& value) {
    std::vector<char> buffer(Struct::getCdrSerializedSize(value) + 8);
    eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
    eprosima::fastcdr::Cdr cdr(fast);
    value.serialize(cdr);
    add(buffer.data(), cdr.getSerializedDataLength());
  }
  std::uint64_t value() const { return state_ ^ (state_ >> 29); }

 private:
  void mix(std::uint64_t word) {
    state_ ^= word * 0x9e3779b97f4a7c15ull;
    state_ = ((state_ << 27) | (state_ >> 37)) * 0xbf58476d1ce4e5b9ull + 0x94d049bb133111ebull;
  }
  std::uint64_t state_ = 0x6a09e667f3bcc908ull;
};

}  // namespace

std::uint64_t goal_fingerprint(const wire_action::PlanGrasps_Goal_& goal) {
  Digest digest;
  digest.add(goal.client_id().uuid().data(), goal.client_id().uuid().size());
  digest.add(goal.target().name());
  digest.add(goal.target().source());
  const auto& positions = goal.target().positions();
  const auto& normals = goal.target().normals();
  digest.add(positions.data(), positions.size() * sizeof(double));
  digest.add(normals.data(), normals.size() * sizeof(double));
  digest.add_serialized(goal.contact_model());
  digest.add_serialized(goal.search());
  digest.add_serialized(goal.hand());
  digest.add_serialized(goal.frame());
  return digest.value();
}

}  // namespace graspga::dds
