#include "io/run_json.h"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace graspga {
namespace {

nlohmann::json vector3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json indices(const Grasp& grasp) { return {grasp[0], grasp[1], grasp[2], grasp[3]}; }

}  // namespace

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
    for (std::size_t i = 0; i < 4; ++i) {
      contacts.push_back(vector3(grasp.contacts[i]));
      normals.push_back(vector3(grasp.normals[i]));
    }
    grasps.push_back({{"indices", indices(grasp.indices)},
                      {"contacts", std::move(contacts)},
                      {"normals", std::move(normals)},
                      {"epsilon", grasp.epsilon}});
  }
  run["grasps"] = std::move(grasps);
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
