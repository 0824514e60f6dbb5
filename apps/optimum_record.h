#pragma once
/// @file
/// What graspga-optimum's two records (graspga.optimum/1 of the exhaustive pass,
/// graspga.certify/1 of --certify) share: their head and how they are written.

#include <nlohmann/json.hpp>
#include <string>

#include "core/quality/grasp_evaluator.h"
#include "core/request/plan_parameters.h"
#include "io/object_source.h"

namespace graspga {

/// A record's head: `schema`, the object (name, source, points, normals' origin), the sampling
/// seed and the contact model.
nlohmann::ordered_json optimum_record(const std::string& schema, const LoadedObject& object,
                                      const GraspProblem& problem, const PlanParameters& p);

/// Writes the record, indented by 1, to `path` ("-": standard output).
/// @throws std::runtime_error if the file cannot be written.
void write_optimum_record(const nlohmann::ordered_json& record, const std::string& path);

}  // namespace graspga
