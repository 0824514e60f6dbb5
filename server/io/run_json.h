#pragma once
/// @file
/// The `graspga.run/1` JSON record of a search run: written by graspga-offline and
/// graspga-request, and the schema the Python front and the viewer use (docs/run-schema.md).

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "core/run_record.h"

namespace graspga {

/// Schema identifier written in every record.
inline constexpr const char* kRunSchema = "graspga.run/1";

/// The record as `graspga.run/1` JSON. Its "contact_model" and "search" objects hold every
/// request field that travels on the wire, under the field's name, in the group of its wire path.
nlohmann::json run_to_json(const RunRecord& record);

/// Writes the record to `path` ("-" for standard output), 2-space indented.
/// @throws std::runtime_error if the file cannot be written.
void write_run_json(const RunRecord& record, const std::string& path);

}  // namespace graspga
