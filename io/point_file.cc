#include "io/point_file.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "io/file_bytes.h"
#include "io/ply_format.h"
#include "io/text_scan.h"

namespace graspga {

using namespace detail;

namespace {

// ---------------------------------------------------------------------------------------------
// Text

PointFile read_text_points(std::string_view text, const std::string& path) {
  const std::string what = "point file '" + path + "'";
  std::vector<double> values;
  std::size_t columns = 0;
  std::size_t first_line = 0;
  LineReader lines(text);
  while (const auto line = lines.next()) {
    std::string_view content = *line;
    if (const std::size_t hash = content.find('#'); hash != std::string_view::npos) {
      content = content.substr(0, hash);
    }
    const auto words = split_words(content);
    if (words.empty()) continue;
    const std::string at = "line " + std::to_string(lines.number()) + ": ";
    if (words.size() != 3 && words.size() != 6) {
      fail(what, at + "expected 3 values (x y z) or 6 (x y z nx ny nz), found " +
                     std::to_string(words.size()));
    }
    if (columns == 0) {
      columns = words.size();
      first_line = lines.number();
    } else if (words.size() != columns) {
      fail(what, at + "has " + std::to_string(words.size()) + " values but line " +
                     std::to_string(first_line) + " has " + std::to_string(columns));
    }
    for (const std::string_view word : words) {
      const auto value = parse_double(word);
      if (!value) fail(what, at + "'" + std::string(word) + "' is not a number");
      values.push_back(*value);
    }
  }
  PointFile result;
  result.has_normals = columns == 6;
  const auto n =
      columns == 0 ? Eigen::Index{0} : static_cast<Eigen::Index>(values.size() / columns);
  result.positions.resize(3, n);
  if (result.has_normals) result.normals.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* row = values.data() + i * static_cast<Eigen::Index>(columns);
    result.positions.col(i) << row[0], row[1], row[2];
    if (result.has_normals) result.normals.col(i) << row[3], row[4], row[5];
  }
  return result;
}

void append_little_endian(std::string& out, double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int byte = 0; byte < 8; ++byte)
    out.push_back(static_cast<char>((bits >> (8 * byte)) & 0xFF));
}

}  // namespace

PointFile read_point_file(const std::string& path) {
  return parse_point_file(read_file_bytes(path, "point file"), path);
}

PointFile parse_point_file(std::string_view bytes, const std::string& path) {
  if (starts_with_ply_magic(bytes)) return read_ply(bytes, path);
  return read_text_points(bytes, path);
}

PlyCounts read_ply_counts(const std::string& path) {
  return parse_ply_counts(read_file_bytes(path, "point file"), path);
}

PlyCounts parse_ply_counts(std::string_view bytes, const std::string& path) {
  const std::string what = "PLY file '" + path + "'";
  if (!starts_with_ply_magic(bytes)) fail(what, "does not start with 'ply'");
  const PlyHeader header = parse_ply_header(bytes, what);
  PlyCounts counts;
  counts.warnings = header.warnings;
  const std::size_t data_size = bytes.size() - header.data_offset;
  for (auto element = header.elements.begin(); element != header.elements.end(); ++element) {
    if (element->name == "vertex") counts.vertices = element->count;
    if (element->name == "face") counts.faces = element->count;
  }
  // Every element, faces included, must fit in the data: assimp allocates what is declared.
  // A header without elements declares nothing (its file then has no points, said later).
  if (!header.elements.empty()) {
    check_declared_sizes(header, header.elements.end() - 1, data_size, what);
  }
  return counts;
}

bool has_ply_magic(std::string_view bytes) { return starts_with_ply_magic(bytes); }

bool is_ply_file(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw std::invalid_argument("point file '" + path + "' does not exist");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument("cannot open point file '" + path + "': " + std::strerror(errno));
  }
  std::string first_line;
  std::getline(in, first_line);
  return has_ply_magic(first_line);
}

void write_ply(const std::string& path, const PointSet& points) {
  validate_point_set(points, "point set for PLY file '" + path + "'");
  std::string out =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment graspga point set: unit inward normals\n"
      "element vertex " +
      std::to_string(points.size()) +
      "\n"
      "property double x\nproperty double y\nproperty double z\n"
      "property double nx\nproperty double ny\nproperty double nz\n"
      "end_header\n";
  out.reserve(out.size() + static_cast<std::size_t>(points.size()) * 6 * 8);
  for (Eigen::Index i = 0; i < points.size(); ++i) {
    for (Eigen::Index d = 0; d < 3; ++d) append_little_endian(out, points.positions(d, i));
    for (Eigen::Index d = 0; d < 3; ++d) append_little_endian(out, points.normals(d, i));
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    throw std::runtime_error("cannot write PLY file '" + path + "': " + std::strerror(errno));
  }
  file.write(out.data(), static_cast<std::streamsize>(out.size()));
  file.close();
  if (!file) throw std::runtime_error("cannot write PLY file '" + path + "': write failed");
}

}  // namespace graspga
