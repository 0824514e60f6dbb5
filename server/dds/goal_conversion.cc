#include "dds/goal_conversion.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace graspga::dds {

Uuid make_uuid() {
  static thread_local std::random_device device;
  Uuid uuid;
  for (std::size_t i = 0; i < uuid.size(); i += 4) {
    const std::uint32_t bits = device();
    for (std::size_t k = 0; k < 4; ++k) uuid[i + k] = static_cast<std::uint8_t>(bits >> (8 * k));
  }
  uuid[6] = static_cast<std::uint8_t>((uuid[6] & 0x0F) | 0x40);  // version 4
  uuid[8] = static_cast<std::uint8_t>((uuid[8] & 0x3F) | 0x80);  // RFC 4122 variant
  return uuid;
}

std::string to_string(const Uuid& uuid) {
  std::string text;
  char byte[3];
  for (std::size_t i = 0; i < uuid.size(); ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) text += '-';
    std::snprintf(byte, sizeof byte, "%02x", uuid[i]);
    text += byte;
  }
  return text;
}

Uuid parse_uuid(const std::string& text) {
  Uuid uuid{};
  std::size_t byte = 0;
  std::string hex;
  for (char c : text) {
    if (c == '-') continue;
    hex += c;
  }
  if (hex.size() != 32 || text.size() != 36) {
    throw std::invalid_argument("'" + text + "' is not a UUID (8-4-4-4-12 hex digits)");
  }
  for (; byte < 16; ++byte) {
    char* end = nullptr;
    const std::string pair = hex.substr(2 * byte, 2);
    const long value = std::strtol(pair.c_str(), &end, 16);
    if (*end != '\0') throw std::invalid_argument("'" + text + "' is not a UUID (bad hex digit)");
    uuid[byte] = static_cast<std::uint8_t>(value);
  }
  return uuid;
}

bool is_zero(const Uuid& uuid) {
  for (auto b : uuid)
    if (b != 0) return false;
  return true;
}

namespace {

[[noreturn]] void reject(const std::string& reason) { throw std::invalid_argument(reason); }

Eigen::Matrix3Xd matrix_from_flat(const std::vector<double>& flat) {
  return Eigen::Map<const Eigen::Matrix3Xd>(flat.data(), 3,
                                            static_cast<Eigen::Index>(flat.size() / 3));
}

std::vector<double> flat_from_matrix(const Eigen::Matrix3Xd& m) {
  return std::vector<double>(m.data(), m.data() + m.size());
}

}  // namespace

PlanRequest to_plan_request(const wire_action::PlanGrasps_Goal_& goal, const GoalLimits& limits) {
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
  validate_positions(request.points.positions, what);

  const auto& normals = object.normals();
  if (normals.empty()) {
    request.normals_given = false;
    request.points.normals.resize(3, 0);
  } else {
    if (normals.size() != positions.size()) {
      reject(what + ": has " + std::to_string(normals.size() / 3) +
             (normals.size() % 3 ? "+" : "") + " normals for " + std::to_string(count) + " points");
    }
    request.points.normals = normalized_normals(matrix_from_flat(normals), what);
  }

  const wire::ContactModel_& contact = goal.contact_model();
  const double angle = contact.friction_half_angle_deg();
  if (!std::isfinite(angle) || angle <= 0.0 || angle >= 90.0) {
    reject("friction half-angle " + std::to_string(angle) + " degrees is outside (0, 90)");
  }
  request.contact_model.friction_half_angle_deg = angle;
  request.contact_model.cone_edges = contact.cone_edges();
  request.contact_model.metric =
      contact.metric().empty() ? QualityMetric::kL1 : parse_quality_metric(contact.metric());
  validate_contact_model(request.contact_model);

  const wire::SearchParameters_& search = goal.search();
  request.search.method = parse_search_method(search.method().empty() ? "ga" : search.method());
  request.search.seed = search.seed();
  request.search.population = search.population();
  request.search.generations = search.generations();
  request.search.crossover_probability = search.crossover_probability();
  request.search.mutation_probability = search.mutation_probability();
  request.search.selection =
      parse_selection_scheme(search.selection().empty() ? "paper" : search.selection());
  validate_search_parameters(request.search);
  if (search.top_k() < 0) reject("top-k " + std::to_string(search.top_k()) + " is negative");
  request.top_k = static_cast<std::size_t>(search.top_k());
  if (search.feedback_every() < 1) {
    reject("feedback every " + std::to_string(search.feedback_every()) + " generations is below 1");
  }
  request.feedback_every = search.feedback_every();
  if (!std::isfinite(search.time_limit_s()) || search.time_limit_s() < 0.0) {
    reject("time limit " + std::to_string(search.time_limit_s()) + " s is negative");
  }
  request.time_limit_s = search.time_limit_s();
  return request;
}

wire_action::PlanGrasps_Goal_ make_goal(const std::string& object_name,
                                        const std::string& object_source,
                                        const Eigen::Matrix3Xd& positions,
                                        const Eigen::Matrix3Xd& normals,
                                        const ContactModel& contact_model,
                                        const SearchParameters& search, std::size_t top_k,
                                        int feedback_every, double time_limit_s) {
  wire_action::PlanGrasps_Goal_ goal;
  goal.target().name(object_name);
  goal.target().source(object_source);
  goal.target().positions(flat_from_matrix(positions));
  goal.target().normals(flat_from_matrix(normals));
  goal.contact_model().friction_half_angle_deg(contact_model.friction_half_angle_deg);
  goal.contact_model().cone_edges(contact_model.cone_edges);
  goal.contact_model().metric(to_string(contact_model.metric));
  goal.search().method(to_string(search.method));
  goal.search().seed(search.seed);
  goal.search().population(search.population);
  goal.search().generations(search.generations);
  goal.search().crossover_probability(search.crossover_probability);
  goal.search().mutation_probability(search.mutation_probability);
  goal.search().selection(to_string(search.selection));
  goal.search().top_k(static_cast<std::int32_t>(top_k));
  goal.search().feedback_every(feedback_every);
  goal.search().time_limit_s(time_limit_s);
  return goal;
}

wire::Grasp_ to_wire_grasp(const GraspRecord& grasp) {
  wire::Grasp_ out;
  for (std::size_t i = 0; i < 4; ++i) {
    out.indices()[i] = grasp.indices[i];
    for (std::size_t k = 0; k < 3; ++k) {
      out.contacts()[3 * i + k] = grasp.contacts[i][static_cast<Eigen::Index>(k)];
      out.normals()[3 * i + k] = grasp.normals[i][static_cast<Eigen::Index>(k)];
    }
  }
  out.epsilon(grasp.epsilon);
  return out;
}

GraspRecord from_wire_grasp(const wire::Grasp_& grasp) {
  GraspRecord out;
  for (std::size_t i = 0; i < 4; ++i) {
    out.indices[i] = grasp.indices()[i];
    out.contacts[i] = Eigen::Vector3d(grasp.contacts()[3 * i], grasp.contacts()[3 * i + 1],
                                      grasp.contacts()[3 * i + 2]);
    out.normals[i] = Eigen::Vector3d(grasp.normals()[3 * i], grasp.normals()[3 * i + 1],
                                     grasp.normals()[3 * i + 2]);
  }
  out.epsilon = grasp.epsilon();
  return out;
}

wire::GenerationStats_ to_wire_stats(const GenerationReport& report) {
  wire::GenerationStats_ stats;
  stats.generation(report.generation);
  stats.evaluations(report.evaluations);
  stats.best_epsilon(report.best_epsilon);
  stats.mean_fitness(report.mean_fitness);
  stats.unique_force_closure(static_cast<std::uint32_t>(report.unique_force_closure));
  for (std::size_t i = 0; i < 4; ++i) stats.best_grasp()[i] = report.best_grasp[i];
  return stats;
}

GenerationReport from_wire_stats(const wire::GenerationStats_& stats) {
  GenerationReport report;
  report.generation = stats.generation();
  report.evaluations = stats.evaluations();
  report.best_epsilon = stats.best_epsilon();
  report.mean_fitness = stats.mean_fitness();
  report.unique_force_closure = stats.unique_force_closure();
  for (std::size_t i = 0; i < 4; ++i) report.best_grasp[i] = stats.best_grasp()[i];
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

RunRecord run_record_from_result(const wire_action::PlanGrasps_Goal_& goal,
                                 const wire_action::PlanGrasps_Result_& result, bool stopped) {
  RunRecord record;
  record.object_name = goal.target().name();
  record.object_source = goal.target().source();
  record.num_points = static_cast<Eigen::Index>(goal.target().positions().size() / 3);
  record.frame.centroid =
      Eigen::Vector3d(result.centroid()[0], result.centroid()[1], result.centroid()[2]);
  record.frame.torque_scale = result.torque_scale();
  record.contact_model.friction_half_angle_deg = goal.contact_model().friction_half_angle_deg();
  record.contact_model.cone_edges = goal.contact_model().cone_edges();
  record.contact_model.metric = parse_quality_metric(goal.contact_model().metric());
  record.search.method = parse_search_method(goal.search().method());
  record.search.seed = goal.search().seed();
  record.search.population = goal.search().population();
  record.search.generations = goal.search().generations();
  record.search.crossover_probability = goal.search().crossover_probability();
  record.search.mutation_probability = goal.search().mutation_probability();
  record.search.selection = parse_selection_scheme(goal.search().selection());
  record.evaluations = result.evaluations();
  record.unique_force_closure = result.unique_force_closure();
  record.final_population_force_closure = result.final_population_force_closure();
  record.stopped = stopped;
  record.elapsed_s = result.elapsed_s();
  for (const auto& stats : result.generations())
    record.generations.push_back(from_wire_stats(stats));
  for (const auto& grasp : result.grasps()) record.grasps.push_back(from_wire_grasp(grasp));
  return record;
}

}  // namespace graspga::dds

namespace graspga::dds {

builtin_interfaces::msg::dds_::Time_ now_stamp() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(since_epoch);
  builtin_interfaces::msg::dds_::Time_ stamp;
  stamp.sec(static_cast<std::int32_t>(seconds.count()));
  stamp.nanosec(static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch - seconds).count()));
  return stamp;
}

}  // namespace graspga::dds
