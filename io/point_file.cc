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

namespace graspga {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& problem) {
  throw std::invalid_argument(what + ": " + problem);
}

std::string read_whole_file(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw std::invalid_argument("point file '" + path + "' does not exist");
  }
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::invalid_argument("point file '" + path + "' is not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument("cannot open point file '" + path + "': " + std::strerror(errno));
  }
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Splits `text` at '\n', dropping a trailing '\r' from each line.
class LineReader {
 public:
  /// @param lines_before  lines of the file before `text`, so that numbers count from its top.
  explicit LineReader(std::string_view text, std::size_t lines_before = 0)
      : text_(text), number_(lines_before) {}

  /// The next line, or nothing at the end of the text.
  std::optional<std::string_view> next() {
    if (position_ >= text_.size()) return std::nullopt;
    std::size_t end = text_.find('\n', position_);
    if (end == std::string_view::npos) end = text_.size();
    std::string_view line = text_.substr(position_, end - position_);
    position_ = end + 1;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }

  /// 1-based number of the line last returned.
  std::size_t number() const { return number_; }
  /// Offset of the first byte after the line last returned.
  std::size_t position() const { return std::min(position_, text_.size()); }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t number_;
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// The whole word as a double ("nan" and "inf" included), or nothing.
std::optional<double> parse_double(std::string_view word) {
  if (word.size() > 1 && word[0] == '+' && word[1] != '-') word.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(std::string_view word) {
  if (word.size() > 1 && word[0] == '+' && word[1] != '-') word.remove_prefix(1);
  long long value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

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
  std::size_t data_offset = 0;  // first byte after end_header's line
  std::size_t data_line = 0;    // number of the first data line (ascii)
};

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
      at_line("unknown header keyword '" + std::string(keyword) + "'");
    }
  }
  if (!has_format) fail(what, "header has no format line");
  header.data_offset = lines.position();
  header.data_line = lines.number() + 1;
  return header;
}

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
  return parse_point_file(read_whole_file(path), path);
}

PointFile parse_point_file(std::string_view bytes, const std::string& path) {
  if (starts_with_ply_magic(bytes)) return read_ply(bytes, path);
  return read_text_points(bytes, path);
}

PlyCounts read_ply_counts(const std::string& path) {
  const std::string text = read_whole_file(path);
  if (!starts_with_ply_magic(text)) fail("PLY file '" + path + "'", "does not start with 'ply'");
  const std::string what = "PLY file '" + path + "'";
  const PlyHeader header = parse_ply_header(text, what);
  PlyCounts counts;
  const std::size_t data_size = text.size() - header.data_offset;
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
  if (!first_line.empty() && first_line.back() == '\r') first_line.pop_back();
  return first_line == "ply";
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
