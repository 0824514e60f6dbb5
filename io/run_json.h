#pragma once
/// @file
/// The `graspga.run/1` JSON record of a search run: written by graspga-offline and
/// graspga-request, and the schema the Python front and the viewer use (docs/run-schema.md).

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "core/request/run_record.h"

namespace graspga {

/// Schema identifier written in every record.
inline constexpr const char* kRunSchema = "graspga.run/1";

/// The record as `graspga.run/1` JSON. Its "contact_model" and "search" objects hold every
/// request field that travels on the wire, under the field's name, in the group of its wire path.
nlohmann::json run_to_json(const RunRecord& record);

/// The record a `graspga.run/1` JSON text holds: the inverse of run_to_json() (a record written
/// and read back is the same record, bit for bit). Unknown members are ignored, as the schema
/// allows; a request field that is absent or null takes its default. Everything else is
/// checked: the schema, each member's type, finite numbers, 4 indices within num_points and 4
/// contacts and normals of 3 numbers a grasp, request fields within their ranges.
/// @param what  names the input in messages, e.g. "run file 'a.json'".
/// @throws std::invalid_argument "WHAT: not JSON: ..." or "WHAT: PATH: PROBLEM", PATH as
///         `grasps[2].contacts[1]` or `search.population`.
RunRecord run_from_json(std::string_view text, const std::string& what);

/// Writes the record to `path` ("-" for standard output), 2-space indented.
/// @throws std::runtime_error if the file cannot be written.
void write_run_json(const RunRecord& record, const std::string& path);

}  // namespace graspga
