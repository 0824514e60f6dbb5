#include "io/ply_format.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "io/text_scan.h"

namespace graspga::detail {
namespace {

std::optional<PlyType> parse_ply_type(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, PlyType>, 16> kNames = {{
      {"char", PlyType::kInt8},
      {"int8", PlyType::kInt8},
      {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},
      {"short", PlyType::kInt16},
      {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},
      {"uint16", PlyType::kUint16},
      {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},
      {"uint", PlyType::kUint32},
      {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},
      {"float32", PlyType::kFloat32},
      {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64},
  }};
  for (const auto& [key, type] : kNames) {
    if (key == name) return type;
  }
  return std::nullopt;
}

std::size_t byte_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool is_integer(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

// Reads the values of element rows from binary data, one property at a time.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view data, bool big_endian) : data_(data), big_endian_(big_endian) {}

  /// The next value of `type`, or nothing if the data ends first.
  std::optional<double> next(PlyType type) {
    const std::size_t size = byte_size(type);
    if (data_.size() - position_ < size) return std::nullopt;
    std::array<unsigned char, 8> bytes{};
    std::memcpy(bytes.data(), data_.data() + position_, size);
    position_ += size;
    if (big_endian_ != kHostIsBigEndian) std::reverse(bytes.begin(), bytes.begin() + size);
    switch (type) {
      case PlyType::kInt8:
        return as<std::int8_t>(bytes);
      case PlyType::kUint8:
        return as<std::uint8_t>(bytes);
      case PlyType::kInt16:
        return as<std::int16_t>(bytes);
      case PlyType::kUint16:
        return as<std::uint16_t>(bytes);
      case PlyType::kInt32:
        return as<std::int32_t>(bytes);
      case PlyType::kUint32:
        return as<std::uint32_t>(bytes);
      case PlyType::kFloat32:
        return as<float>(bytes);
      case PlyType::kFloat64:
        return as<double>(bytes);
    }
    return std::nullopt;
  }

  std::size_t remaining() const { return data_.size() - position_; }

 private:
  static inline const bool kHostIsBigEndian = [] {
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 0;
  }();

  template <typename T>
  static double as(const std::array<unsigned char, 8>& bytes) {
    T value;
    std::memcpy(&value, bytes.data(), sizeof(T));
    return static_cast<double>(value);
  }

  std::string_view data_;
  std::size_t position_ = 0;
  bool big_endian_;
};

// Where x, y, z and nx, ny, nz sit among the vertex properties.
struct VertexLayout {
  std::array<std::size_t, 3> position{};
  std::array<std::size_t, 3> normal{};
  bool has_normals = false;
};

VertexLayout vertex_layout(const PlyElement& vertex, const std::string& what) {
  const auto find = [&](const char* name) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      if (vertex.properties[k].name == name) {
        if (vertex.properties[k].is_list) {
          fail(what, "vertex property '" + std::string(name) + "' is a list, expected a scalar");
        }
        return k;
      }
    }
    return std::nullopt;
  };
  VertexLayout layout;
  const std::array<const char*, 3> position_names = {"x", "y", "z"};
  const std::array<const char*, 3> normal_names = {"nx", "ny", "nz"};
  int normals_found = 0;
  for (std::size_t d = 0; d < 3; ++d) {
    const auto p = find(position_names[d]);
    if (!p) fail(what, "vertex element has no property '" + std::string(position_names[d]) + "'");
    layout.position[d] = *p;
    if (const auto n = find(normal_names[d])) {
      layout.normal[d] = *n;
      ++normals_found;
    }
  }
  if (normals_found != 0 && normals_found != 3) {
    fail(what, "vertex element has only some of the normal properties nx, ny, nz");
  }
  layout.has_normals = normals_found == 3;
  return layout;
}

// Reads one element row into `values` (list properties are read and dropped).
void read_binary_row(BinaryCursor& cursor, const PlyElement& element, std::uint64_t row,
                     std::vector<double>& values, const std::string& what) {
  const auto truncated = [&]() {
    fail(what, "data ends inside " + element.name + " " + std::to_string(row) + " of " +
                   std::to_string(element.count));
  };
  for (std::size_t k = 0; k < element.properties.size(); ++k) {
    const PlyProperty& property = element.properties[k];
    if (!property.is_list) {
      const auto value = cursor.next(property.type);
      if (!value) truncated();
      values[k] = *value;
      continue;
    }
    const auto count = cursor.next(property.count_type);
    if (!count) truncated();
    if (*count < 0) {
      fail(what, element.name + " " + std::to_string(row) + ": negative list length for '" +
                     property.name + "'");
    }
    for (double item = 0; item < *count; ++item) {
      if (!cursor.next(property.type)) truncated();
    }
  }
}

void read_ascii_row(LineReader& lines, const PlyElement& element, std::uint64_t row,
                    std::vector<double>& values, const std::string& what) {
  const auto line = lines.next();
  if (!line) {
    fail(what, "data ends before " + element.name + " " + std::to_string(row) + " of " +
                   std::to_string(element.count));
  }
  const auto at_line = [&](const std::string& problem) {
    fail(what, "line " + std::to_string(lines.number()) + " (" + element.name + " " +
                   std::to_string(row) + "): " + problem);
  };
  const auto words = split_words(*line);
  std::size_t w = 0;
  const auto next_word = [&](const PlyProperty& property) {
    if (w >= words.size()) {
      at_line("too few values: missing '" + property.name + "'");
    }
    return words[w++];
  };
  const auto parse = [&](std::string_view word, PlyType type, const std::string& name) {
    if (is_integer(type)) {
      const auto value = parse_integer(word);
      if (!value) at_line("'" + std::string(word) + "' is not an integer for '" + name + "'");
      return static_cast<double>(*value);
    }
    const auto value = parse_double(word);
    if (!value) at_line("'" + std::string(word) + "' is not a number for '" + name + "'");
    return *value;
  };
  for (std::size_t k = 0; k < element.properties.size(); ++k) {
    const PlyProperty& property = element.properties[k];
    if (!property.is_list) {
      values[k] = parse(next_word(property), property.type, property.name);
      continue;
    }
    const double count = parse(next_word(property), property.count_type, property.name);
    if (count < 0) at_line("negative list length for '" + property.name + "'");
    for (double item = 0; item < count; ++item)
      parse(next_word(property), property.type, property.name);
  }
  if (w != words.size()) {
    at_line("expected " + std::to_string(w) + " values, found " + std::to_string(words.size()));
  }
}

// The fewest bytes a row of `element` takes: in binary its scalars and list counts (a list may
// be empty); in ascii a character and a separator for each of those values.
std::uint64_t min_row_bytes(const PlyElement& element, PlyFormat format) {
  std::uint64_t bytes = 0;
  for (const PlyProperty& property : element.properties) {
    if (format == PlyFormat::kAscii) {
      bytes += 2;
    } else {
      bytes += byte_size(property.is_list ? property.count_type : property.type);
    }
  }
  // An ascii row is a line even with no properties.
  return format == PlyFormat::kAscii ? std::max<std::uint64_t>(bytes, 1) : bytes;
}

}  // namespace

// The line "ply" (a trailing '\r' allowed), not a longer word.
bool starts_with_ply_magic(std::string_view text) {
  LineReader lines(text);
  const auto first = lines.next();
  return first && *first == "ply";
}

PlyHeader parse_ply_header(std::string_view text, const std::string& what) {
  LineReader lines(text);
  lines.next();  // "ply", checked by the caller
  PlyHeader header;
  bool has_format = false;
  const auto at_line = [&](const std::string& problem) {
    fail(what, "line " + std::to_string(lines.number()) + ": " + problem);
  };
  while (true) {
    const auto line = lines.next();
    if (!line) fail(what, "header has no end_header line");
    const auto words = split_words(*line);
    if (words.empty()) at_line("empty header line");
    const std::string_view keyword = words[0];
    if (keyword == "end_header") {
      if (words.size() != 1) at_line("unexpected words after end_header");
      break;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      if (has_format) at_line("second format line");
      if (words.size() != 3 || words[2] != "1.0") {
        at_line("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      }
      if (words[1] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        at_line("unknown format '" + std::string(words[1]) + "'");
      }
      has_format = true;
    } else if (keyword == "element") {
      if (words.size() != 3) at_line("expected 'element <name> <count>'");
      const auto count = parse_integer(words[2]);
      if (!count || *count < 0) at_line("bad element count '" + std::string(words[2]) + "'");
      for (const PlyElement& element : header.elements) {
        if (element.name == words[1]) at_line("second element '" + element.name + "'");
      }
      header.elements.push_back(
          {std::string(words[1]), static_cast<std::uint64_t>(*count), {}, lines.number()});
    } else if (keyword == "property") {
      if (header.elements.empty()) at_line("property before any element");
      PlyProperty property;
      if (words.size() == 5 && words[1] == "list") {
        const auto count_type = parse_ply_type(words[2]);
        const auto item_type = parse_ply_type(words[3]);
        if (!count_type || !is_integer(*count_type)) {
          at_line("bad list count type '" + std::string(words[2]) + "'");
        }
        if (!item_type) at_line("unknown property type '" + std::string(words[3]) + "'");
        property = {std::string(words[4]), *item_type, true, *count_type};
      } else if (words.size() == 3) {
        const auto type = parse_ply_type(words[1]);
        if (!type) at_line("unknown property type '" + std::string(words[1]) + "'");
        property = {std::string(words[2]), *type, false, PlyType::kUint8};
      } else {
        at_line("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      PlyElement& element = header.elements.back();
      for (const PlyProperty& other : element.properties) {
        if (other.name == property.name) {
          at_line("second property '" + property.name + "' in element '" + element.name + "'");
        }
      }
      element.properties.push_back(property);
    } else {
      // Not a PLY keyword: a line some exporter wrote (Blender 2.4's "Created by Blender3D
      // ..."). assimp skips such lines; so does graspga, saying so. Nothing it could declare is
      // taken from it: elements and properties come from their own lines only.
      header.warnings.push_back(what + ": line " + std::to_string(lines.number()) +
                                ": skipped the header line '" + std::string(*line) +
                                "' (unknown keyword '" + std::string(keyword) + "')");
    }
  }
  if (!has_format) fail(what, "header has no format line");
  header.data_offset = lines.position();
  header.data_line = lines.number() + 1;
  return header;
}

// Refuses, before anything is allocated for them, element counts that the data cannot hold:
// the rows up to and including the vertices' must fit in `data_size` bytes at their smallest.
void check_declared_sizes(const PlyHeader& header, std::vector<PlyElement>::const_iterator vertex,
                          std::size_t data_size, const std::string& what) {
  std::uint64_t needed = 0;
  for (auto element = header.elements.begin(); element <= vertex; ++element) {
    const std::uint64_t row = min_row_bytes(*element, header.format);
    // A binary row of no properties takes no bytes; such rows are skipped, however many.
    if (row == 0) continue;
    const bool overflows =
        element->count > (std::numeric_limits<std::uint64_t>::max() - needed) / row;
    if (overflows || needed + element->count * row > data_size) {
      const std::string at_least =
          overflows ? "more than 2^64" : std::to_string(needed + element->count * row);
      fail(what, "element '" + element->name + "' declares " + std::to_string(element->count) +
                     " rows, at least " + at_least + " bytes, but the data has only " +
                     std::to_string(data_size) + " bytes");
    }
    needed += element->count * row;
  }
}

PointFile read_ply(std::string_view text, const std::string& path) {
  const std::string what = "PLY file '" + path + "'";
  const PlyHeader header = parse_ply_header(text, what);
  const auto vertex = std::find_if(header.elements.begin(), header.elements.end(),
                                   [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == header.elements.end()) fail(what, "header has no vertex element");
  const VertexLayout layout = vertex_layout(*vertex, what);

  const std::string_view data = text.substr(header.data_offset);
  check_declared_sizes(header, vertex, data.size(), what);
  PointFile result;
  result.warnings = header.warnings;
  result.has_normals = layout.has_normals;
  const auto n = static_cast<Eigen::Index>(vertex->count);
  result.positions.resize(3, n);
  if (layout.has_normals) result.normals.resize(3, n);

  const bool binary = header.format != PlyFormat::kAscii;
  BinaryCursor cursor(data, header.format == PlyFormat::kBinaryBigEndian);
  LineReader lines(data, header.data_line - 1);
  // Rows of elements before "vertex" are read to find where the vertices start; the elements
  // after it (a mesh's faces) are not needed.
  for (auto element = header.elements.begin(); element <= vertex; ++element) {
    std::vector<double> values(element->properties.size());
    if (binary && element->properties.empty() && element != vertex) continue;  // no bytes
    for (std::uint64_t row = 0; row < element->count; ++row) {
      if (binary) {
        read_binary_row(cursor, *element, row, values, what);
      } else {
        read_ascii_row(lines, *element, row, values, what);
      }
      if (element != vertex) continue;
      const auto i = static_cast<Eigen::Index>(row);
      for (std::size_t d = 0; d < 3; ++d) {
        const auto r = static_cast<Eigen::Index>(d);
        result.positions(r, i) = values[layout.position[d]];
        if (layout.has_normals) result.normals(r, i) = values[layout.normal[d]];
      }
    }
  }
  return result;
}

}  // namespace graspga::detail
