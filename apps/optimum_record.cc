#include "apps/optimum_record.h"

#include <fstream>
#include <iostream>
#include <stdexcept>

namespace graspga {

nlohmann::ordered_json optimum_record(const std::string& schema, const LoadedObject& object,
                                      const GraspProblem& problem, const PlanParameters& p) {
  nlohmann::ordered_json record;
  record["schema"] = schema;
  record["object"] = {{"name", object.name},
                      {"source", object.source},
                      {"points", problem.size()},
                      {"normals_origin", object.normals_origin}};
  record["sampling_seed"] = p.search.seed;
  record["contact_model"] = {{"friction_half_angle_deg", p.contact_model.friction_half_angle_deg},
                             {"cone_edges", p.contact_model.cone_edges},
                             {"metric", to_string(p.contact_model.metric)}};
  return record;
}

void write_optimum_record(const nlohmann::ordered_json& record, const std::string& path) {
  const std::string text = record.dump(1) + "\n";
  if (path == "-") {
    std::cout << text << std::flush;
    return;
  }
  std::ofstream out(path);
  if (!(out << text)) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace graspga
