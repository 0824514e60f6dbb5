#pragma once
/// @file
/// A file's bytes, read once: every reader of graspga_io parses the bytes it is given, so that
/// a load opens its file once, whatever checks come before the parse.

#include <string>

namespace graspga {

/// The whole file, opened once.
/// @param noun  what the file is, for messages: "point file", "mesh file", ...
/// @throws std::invalid_argument "NOUN 'PATH' does not exist", "NOUN 'PATH' is not a regular
///         file" or "cannot open NOUN 'PATH': REASON".
std::string read_file_bytes(const std::string& path, const std::string& noun);

}  // namespace graspga
