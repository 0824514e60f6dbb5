#pragma once
/// @file
/// The PLY format as the point-file reader reads it: the header (format, elements and their
/// properties) and the vertex rows, with every declared size checked against the data before
/// anything is allocated. Internal to graspga_io (io/point_file.h is the API).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/point_file.h"

namespace graspga::detail {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the item type for a list
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t header_line = 0;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;        // first byte after end_header's line
  std::size_t data_line = 0;          // number of the first data line (ascii)
  std::vector<std::string> warnings;  // header lines skipped, as "WHAT: line N: ..."
};

/// The line "ply" (a trailing '\r' allowed), not a longer word.
bool starts_with_ply_magic(std::string_view text);

/// The header of a PLY text whose first line is "ply"; `what` names the file in messages.
/// @throws std::invalid_argument "WHAT: line N: PROBLEM" for a header error.
PlyHeader parse_ply_header(std::string_view text, const std::string& what);

/// Refuses, before anything is allocated for them, element counts that the data cannot hold:
/// the rows up to and including `vertex`'s must fit in `data_size` bytes at their smallest.
/// @throws std::invalid_argument naming the element, its rows and the bytes.
void check_declared_sizes(const PlyHeader& header, std::vector<PlyElement>::const_iterator vertex,
                          std::size_t data_size, const std::string& what);

/// The vertices of a PLY text (read_point_file()'s PLY half).
PointFile read_ply(std::string_view text, const std::string& path);

}  // namespace graspga::detail
