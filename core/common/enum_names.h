#pragma once
/// @file
/// Enumerations spelled by a table of names (one per enumerator, in declaration order), so that
/// parsing, printing and the request-field table (plan_parameters.h) share one list.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace graspga {

/// "a, b or c".
template <std::size_t N>
std::string join_names(const std::array<std::string_view, N>& names) {
  std::string text;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) text += i + 1 == N ? " or " : ", ";
    text += names[i];
  }
  return text;
}

/// The name of an enumerator.
template <typename Enum, std::size_t N>
std::string enum_name(Enum value, const std::array<std::string_view, N>& names) {
  const auto index = static_cast<std::size_t>(value);
  return index < N ? std::string(names[index]) : std::string(names[0]);
}

/// The enumerator named `text` (ASCII case-insensitive, so "l1" is "L1").
/// @throws std::invalid_argument "unknown WHAT 'TEXT' (expected a, b or c)".
template <typename Enum, std::size_t N>
Enum parse_enum(const std::string& text, const std::array<std::string_view, N>& names,
                const char* what) {
  for (std::size_t i = 0; i < N; ++i) {
    const std::string_view name = names[i];
    bool same = name.size() == text.size();
    for (std::size_t k = 0; same && k < name.size(); ++k) {
      const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
      same = lower(name[k]) == lower(text[k]);
    }
    if (same) return static_cast<Enum>(i);
  }
  throw std::invalid_argument(std::string("unknown ") + what + " '" + text + "' (expected " +
                              join_names(names) + ")");
}

}  // namespace graspga
