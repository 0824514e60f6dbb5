#include "io/run_json.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

namespace graspga {
namespace {

nlohmann::json vector3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json indices(const Grasp& grasp) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto index : grasp) out.push_back(index);
  return out;
}

nlohmann::json pose_json(const GraspPose& pose) {
  const Eigen::Quaterniond& q = pose.orientation;
  return {{"position", vector3(pose.position)}, {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

/// A hand at a grasp (docs/run-schema.md, "Hands"); clearance null without object points.
nlohmann::json hand_json(const HandConfiguration& hand) {
  nlohmann::json tips = nlohmann::json::array();
  for (const Eigen::Vector3d& tip : hand.tip_centres) tips.push_back(vector3(tip));
  nlohmann::json entry = {{"hand", hand.hand},
                          {"palm", pose_json(hand.palm)},
                          {"joint_names", hand.joint_names},
                          {"joint_positions", hand.joint_positions},
                          {"pre_grasp_positions", hand.pre_grasp_positions},
                          {"fingers", hand.fingers},
                          {"tip_centres", std::move(tips)},
                          {"tip_distances", hand.tip_distances}};
  entry["clearance"] = std::isfinite(hand.clearance) ? nlohmann::json(hand.clearance) : nullptr;
  return entry;
}

// Reads members of a parsed record, naming the path of whatever is wrong.
class RecordReader {
 public:
  explicit RecordReader(std::string what) : what_(std::move(what)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw std::invalid_argument(what_ + ": " + path + ": " + problem);
  }

  const nlohmann::json& member(const nlohmann::json& object, const std::string& path,
                               const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(join(path, key), "missing");
    return *it;
  }

  const nlohmann::json& object(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_object()) fail(path, "expected an object, got " + describe(value));
    return value;
  }

  const nlohmann::json& array(const nlohmann::json& value, const std::string& path,
                              std::size_t size = kAnySize) const {
    if (!value.is_array()) fail(path, "expected an array, got " + describe(value));
    if (size != kAnySize && value.size() != size) {
      fail(path,
           "expected " + std::to_string(size) + " elements, got " + std::to_string(value.size()));
    }
    return value;
  }

  double real(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, "expected a number, got " + describe(value));
    const double number = value.get<double>();
    if (!std::isfinite(number)) fail(path, "not finite");
    return number;
  }

  std::int64_t integer(const nlohmann::json& value, const std::string& path, std::int64_t lo,
                       std::int64_t hi) const {
    if (!value.is_number_integer()) fail(path, "expected an integer, got " + describe(value));
    if (value.is_number_unsigned() && value.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
      fail(path,
           value.dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    const auto number = value.get<std::int64_t>();
    if (number < lo || number > hi) {
      fail(path, std::to_string(number) + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    }
    return number;
  }

  std::string text(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_string()) fail(path, "expected a string, got " + describe(value));
    return value.get<std::string>();
  }

  bool boolean(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_boolean()) fail(path, "expected true or false, got " + describe(value));
    return value.get<bool>();
  }

  Eigen::Vector3d vector3(const nlohmann::json& value, const std::string& path) const {
    array(value, path, 3);
    return {real(value[0], path + "[0]"), real(value[1], path + "[1]"),
            real(value[2], path + "[2]")};
  }

  Grasp indices(const nlohmann::json& value, const std::string& path, std::int64_t points,
                int fingers) const {
    array(value, path, static_cast<std::size_t>(fingers));
    Grasp grasp = Grasp::zeros(fingers);
    for (std::size_t i = 0; i < grasp.size(); ++i) {
      grasp[i] = static_cast<int>(integer(value[i], path + "[" + std::to_string(i) + "]", 0,
                                          std::max<std::int64_t>(points - 1, 0)));
    }
    return grasp;
  }

  /// A list of `size` reals (kAnySize: any number).
  std::vector<double> reals(const nlohmann::json& value, const std::string& path,
                            std::size_t size) const {
    std::vector<double> out;
    const auto& list = array(value, path, size);
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(real(list[i], at(path, i)));
    return out;
  }

  /// A list of `size` strings (kAnySize: any number).
  std::vector<std::string> texts(const nlohmann::json& value, const std::string& path,
                                 std::size_t size) const {
    std::vector<std::string> out;
    const auto& list = array(value, path, size);
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(text(list[i], at(path, i)));
    return out;
  }

  /// A grasp's `hand` of D contacts (docs/run-schema.md), as hand_json() writes it.
  HandConfiguration hand(const nlohmann::json& value, const std::string& path,
                         std::size_t d) const {
    const auto& entry = object(value, path);
    const auto field = [&](const char* key) -> const nlohmann::json& {
      return member(entry, path, key);
    };
    HandConfiguration hand;
    hand.hand = text(field("hand"), join(path, "hand"));
    const std::string palm_path = join(path, "palm");
    const auto& palm = object(field("palm"), palm_path);
    hand.palm.position = vector3(member(palm, palm_path, "position"), join(palm_path, "position"));
    const std::vector<double> q =
        reals(member(palm, palm_path, "orientation"), join(palm_path, "orientation"), 4);
    hand.palm.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
    hand.joint_names = texts(field("joint_names"), join(path, "joint_names"), kAnySize);
    const std::size_t joints = hand.joint_names.size();
    hand.joint_positions = reals(field("joint_positions"), join(path, "joint_positions"), joints);
    hand.pre_grasp_positions =
        reals(field("pre_grasp_positions"), join(path, "pre_grasp_positions"), joints);
    hand.fingers = texts(field("fingers"), join(path, "fingers"), d);
    const auto& tips = array(field("tip_centres"), join(path, "tip_centres"), d);
    for (std::size_t i = 0; i < d; ++i) {
      hand.tip_centres.push_back(vector3(tips[i], at(join(path, "tip_centres"), i)));
    }
    hand.tip_distances = reals(field("tip_distances"), join(path, "tip_distances"), d);
    const auto& clearance = field("clearance");
    hand.clearance = clearance.is_null() ? std::numeric_limits<double>::infinity()
                                         : real(clearance, join(path, "clearance"));
    return hand;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string at(const std::string& path, std::size_t index) {
    return path + "[" + std::to_string(index) + "]";
  }

  static constexpr std::size_t kAnySize = static_cast<std::size_t>(-1);

 private:
  static std::string describe(const nlohmann::json& value) {
    std::string text = value.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return std::string(value.type_name()) + " " + text;
  }

  std::string what_;
};

}  // namespace

RunRecord run_from_json(std::string_view text, const std::string& what) {
  nlohmann::json run;
  try {
    run = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& error) {  // a syntax error, a number too big
    throw std::invalid_argument(what + ": not JSON: " + error.what());
  }
  const RecordReader read(what);
  read.object(run, "the record");
  const std::string schema = read.text(read.member(run, "", "schema"), "schema");
  if (schema != kRunSchema) {
    read.fail("schema", "'" + schema + "' is not " + std::string(kRunSchema));
  }
  RunRecord record;
  const auto& object = read.object(read.member(run, "", "object"), "object");
  record.object_name = read.text(read.member(object, "object", "name"), "object.name");
  record.object_source = read.text(read.member(object, "object", "source"), "object.source");
  const std::int64_t points =
      read.integer(read.member(object, "object", "num_points"), "object.num_points", kMinimumPoints,
                   std::numeric_limits<int>::max());
  record.num_points = static_cast<Eigen::Index>(points);
  record.frame.centroid =
      read.vector3(read.member(object, "object", "centroid"), "object.centroid");
  record.frame.torque_scale =
      read.real(read.member(object, "object", "torque_scale"), "object.torque_scale");
  for (const RequestField& field : request_fields()) {
    const auto dot = field.wire.find('.');
    if (dot == std::string::npos) continue;
    const std::string group = field.wire.substr(0, dot);
    const std::string path = group + "." + field.name;
    const auto group_it = run.find(group);
    if (group_it == run.end() || group_it->is_null()) continue;
    read.object(*group_it, group);
    const auto value = group_it->find(field.name);
    if (value == group_it->end() || value->is_null()) continue;
    FieldValue given;
    if (field.type == FieldType::kInteger) {
      given = read.integer(*value, path, std::numeric_limits<std::int64_t>::min(),
                           std::numeric_limits<std::int64_t>::max());
    } else if (field.type == FieldType::kReal) {
      given = read.real(*value, path);
    } else if (field.type == FieldType::kTuples) {
      RealTuples tuples;
      read.array(*value, path);
      for (std::size_t t = 0; t < value->size(); ++t) {
        const std::string at = RecordReader::at(path, t);
        const auto& tuple = read.array((*value)[t], at, static_cast<std::size_t>(field.arity));
        std::vector<double> numbers;
        for (std::size_t i = 0; i < tuple.size(); ++i) {
          numbers.push_back(read.real(tuple[i], RecordReader::at(at, i)));
        }
        tuples.push_back(std::move(numbers));
      }
      given = std::move(tuples);
    } else {
      given = read.text(*value, path);
    }
    try {
      set_field(record.parameters, field, given);
    } catch (const FieldError& error) {
      read.fail(path, error.detail());
    }
  }
  try {
    validate_plan_parameters(record.parameters);
  } catch (const FieldError& error) {
    read.fail(error.field(), error.detail());
  }
  const int fingers = record.parameters.search.fingers;
  record.evaluations = read.integer(read.member(run, "", "evaluations"), "evaluations", 0,
                                    std::numeric_limits<std::int64_t>::max());
  record.unique_force_closure = static_cast<std::size_t>(
      read.integer(read.member(run, "", "unique_force_closure"), "unique_force_closure", 0,
                   std::numeric_limits<std::int64_t>::max()));
  record.final_population_force_closure = static_cast<std::size_t>(
      read.integer(read.member(run, "", "final_population_force_closure"),
                   "final_population_force_closure", 0, std::numeric_limits<std::int64_t>::max()));
  record.stopped = read.boolean(read.member(run, "", "stopped"), "stopped");
  record.elapsed_s = read.real(read.member(run, "", "elapsed_s"), "elapsed_s");

  const auto& generations = read.array(read.member(run, "", "generations"), "generations");
  record.generations.reserve(generations.size());
  for (std::size_t g = 0; g < generations.size(); ++g) {
    const std::string path = RecordReader::at("generations", g);
    const auto& entry = read.object(generations[g], path);
    GenerationReport report;
    report.generation =
        static_cast<int>(read.integer(read.member(entry, path, "generation"), path + ".generation",
                                      0, std::numeric_limits<int>::max()));
    report.evaluations =
        read.integer(read.member(entry, path, "evaluations"), path + ".evaluations", 0,
                     std::numeric_limits<std::int64_t>::max());
    report.best_epsilon =
        read.real(read.member(entry, path, "best_epsilon"), path + ".best_epsilon");
    report.mean_fitness =
        read.real(read.member(entry, path, "mean_fitness"), path + ".mean_fitness");
    report.unique_force_closure = static_cast<std::size_t>(
        read.integer(read.member(entry, path, "unique_force_closure"),
                     path + ".unique_force_closure", 0, std::numeric_limits<std::int64_t>::max()));
    report.best_grasp =
        read.indices(read.member(entry, path, "best_grasp"), path + ".best_grasp", points, fingers);
    record.generations.push_back(report);
  }

  const auto& grasps = read.array(read.member(run, "", "grasps"), "grasps");
  record.grasps.reserve(grasps.size());
  for (std::size_t k = 0; k < grasps.size(); ++k) {
    const std::string path = RecordReader::at("grasps", k);
    const auto& entry = read.object(grasps[k], path);
    GraspRecord grasp;
    grasp.indices =
        read.indices(read.member(entry, path, "indices"), path + ".indices", points, fingers);
    const auto d = static_cast<std::size_t>(fingers);
    const auto& contacts = read.array(read.member(entry, path, "contacts"), path + ".contacts", d);
    const auto& normals = read.array(read.member(entry, path, "normals"), path + ".normals", d);
    for (std::size_t i = 0; i < d; ++i) {
      grasp.contacts.push_back(read.vector3(contacts[i], RecordReader::at(path + ".contacts", i)));
      grasp.normals.push_back(read.vector3(normals[i], RecordReader::at(path + ".normals", i)));
    }
    grasp.epsilon = read.real(read.member(entry, path, "epsilon"), path + ".epsilon");
    // The measures a run asked for (docs/run-schema.md); absent from runs without them.
    const auto measure = [&](const char* key, std::optional<double>& out) {
      if (entry.contains(key)) out = read.real(entry.at(key), path + "." + key);
    };
    measure("volume", grasp.measures.volume);
    measure("robust_mean", grasp.measures.robust_mean);
    measure("robust_p10", grasp.measures.robust_p10);
    try {  // derived from the contacts; records before the pose existed have none
      grasp.pose = grasp_pose(grasp.contacts, grasp.normals);
    } catch (const std::invalid_argument& error) {
      read.fail(path + ".contacts", error.what());
    }
    if (entry.contains("hand")) grasp.hand = read.hand(entry.at("hand"), path + ".hand", d);
    record.grasps.push_back(grasp);
  }
  // With a hand (docs/hands.md): the counts, and the factor the object was scaled by.
  if (object.contains("scale")) record.object_scale = read.real(object.at("scale"), "object.scale");
  if (run.contains("hand_fits")) {
    const auto& fits = read.object(run.at("hand_fits"), "hand_fits");
    const auto count = [&](const char* key) {
      return read.integer(read.member(fits, "hand_fits", key), std::string("hand_fits.") + key, 0,
                          std::numeric_limits<std::int64_t>::max());
    };
    record.hand_fits =
        HandFitCounts{read.text(read.member(fits, "hand_fits", "hand"), "hand_fits.hand"),
                      count("tried"), count("fitted")};
  }
  return record;
}

nlohmann::json run_to_json(const RunRecord& record) {
  nlohmann::json run;
  run["schema"] = kRunSchema;
  run["object"] = {{"name", record.object_name},
                   {"source", record.object_source},
                   {"num_points", record.num_points},
                   {"centroid", vector3(record.frame.centroid)},
                   {"torque_scale", record.frame.torque_scale}};
  for (const RequestField& field : request_fields()) {
    const auto dot = field.wire.find('.');
    if (dot == std::string::npos) continue;
    std::visit([&](const auto& value) { run[field.wire.substr(0, dot)][field.name] = value; },
               field.get(record.parameters));
  }
  run["evaluations"] = record.evaluations;
  run["unique_force_closure"] = record.unique_force_closure;
  run["final_population_force_closure"] = record.final_population_force_closure;
  run["stopped"] = record.stopped;
  run["elapsed_s"] = record.elapsed_s;
  nlohmann::json generations = nlohmann::json::array();
  for (const GenerationReport& g : record.generations) {
    generations.push_back({{"generation", g.generation},
                           {"evaluations", g.evaluations},
                           {"best_epsilon", g.best_epsilon},
                           {"mean_fitness", g.mean_fitness},
                           {"unique_force_closure", g.unique_force_closure},
                           {"best_grasp", indices(g.best_grasp)}});
  }
  run["generations"] = std::move(generations);
  nlohmann::json grasps = nlohmann::json::array();
  for (const GraspRecord& grasp : record.grasps) {
    nlohmann::json contacts = nlohmann::json::array();
    nlohmann::json normals = nlohmann::json::array();
    for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
      contacts.push_back(vector3(grasp.contacts[i]));
      normals.push_back(vector3(grasp.normals[i]));
    }
    nlohmann::json entry = {{"indices", indices(grasp.indices)},
                            {"contacts", std::move(contacts)},
                            {"normals", std::move(normals)},
                            {"epsilon", grasp.epsilon},
                            {"pose", pose_json(grasp.pose)}};
    if (grasp.measures.volume) entry["volume"] = *grasp.measures.volume;
    if (grasp.measures.robust_mean) entry["robust_mean"] = *grasp.measures.robust_mean;
    if (grasp.measures.robust_p10) entry["robust_p10"] = *grasp.measures.robust_p10;
    if (grasp.hand) entry["hand"] = hand_json(*grasp.hand);
    grasps.push_back(std::move(entry));
  }
  run["grasps"] = std::move(grasps);
  if (record.object_scale != 1.0) run["object"]["scale"] = record.object_scale;
  if (record.hand_fits) {
    run["hand_fits"] = {{"hand", record.hand_fits->hand},
                        {"tried", record.hand_fits->tried},
                        {"fitted", record.hand_fits->fitted}};
  }
  return run;
}

void write_run_json(const RunRecord& record, const std::string& path) {
  const std::string text = run_to_json(record).dump(2) + "\n";
  if (path == "-") {
    std::cout << text << std::flush;
    return;
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace graspga
