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

GraspRecord grasp_record(const PointSet& points, const Grasp& grasp, double epsilon) {
  GraspRecord record;
  record.indices = grasp;
  record.epsilon = epsilon;
  for (std::size_t i = 0; i < 4; ++i) {
    record.contacts[i] = points.positions.col(grasp[i]);
    record.normals[i] = points.normals.col(grasp[i]);
  }
  return record;
}

std::vector<GraspRecord> best_grasp_records(const ForceClosureArchive& archive,
                                            const PointSet& points, std::size_t top_k) {
  std::vector<GraspRecord> records;
  for (const ArchivedGrasp& grasp : archive.best(top_k)) {
    records.push_back(grasp_record(points, grasp.indices, grasp.epsilon));
  }
  return records;
}

RunRecord make_run_record(const std::string& object_name, const std::string& object_source,
                          const PointSet& points, const WrenchFrame& frame,
                          const ContactModel& model, const SearchParameters& search,
                          const SearchResult& result, double elapsed_s, std::size_t top_k) {
  RunRecord record;
  record.object_name = object_name;
  record.object_source = object_source;
  record.num_points = points.size();
  record.frame = frame;
  record.contact_model = model;
  record.search = search;
  record.evaluations = result.evaluations;
  record.unique_force_closure = result.archive.size();
  record.final_population_force_closure = result.final_population_force_closure;
  record.stopped = result.stopped;
  record.elapsed_s = elapsed_s;
  record.generations = result.generations;
  record.grasps = best_grasp_records(result.archive, points, top_k);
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
  run["contact_model"] = {{"friction_half_angle_deg", record.contact_model.friction_half_angle_deg},
                          {"cone_edges", record.contact_model.cone_edges},
                          {"metric", to_string(record.contact_model.metric)}};
  run["search"] = {{"method", to_string(record.search.method)},
                   {"seed", record.search.seed},
                   {"population", record.search.population},
                   {"generations", record.search.generations},
                   {"crossover_probability", record.search.crossover_probability},
                   {"mutation_probability", record.search.mutation_probability},
                   {"selection", to_string(record.search.selection)},
                   {"mutation_scheme", to_string(record.search.mutation)}};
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
