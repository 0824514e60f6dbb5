#pragma once
/// @file
/// Scanning text for the point-file readers: lines, words and numbers, with the file and line
/// in every error. Internal to graspga_io.

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace graspga::detail {

[[noreturn]] inline void fail(const std::string& what, const std::string& problem) {
  throw std::invalid_argument(what + ": " + problem);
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

inline std::vector<std::string_view> split_words(std::string_view line) {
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
inline std::optional<double> parse_double(std::string_view word) {
  if (word.size() > 1 && word[0] == '+' && word[1] != '-') word.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

inline std::optional<long long> parse_integer(std::string_view word) {
  if (word.size() > 1 && word[0] == '+' && word[1] != '-') word.remove_prefix(1);
  long long value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

}  // namespace graspga::detail
