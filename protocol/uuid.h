#pragma once
/// @file
/// 16-byte ids of goals, clients and cancel requests (ROS 2 unique_identifier_msgs/UUID).

#include <array>
#include <cstdint>
#include <string>

namespace graspga::dds {

using Uuid = std::array<std::uint8_t, 16>;

/// A random version-4 UUID (from std::random_device).
Uuid make_uuid();
/// 8-4-4-4-12 lowercase hex.
std::string to_string(const Uuid& uuid);
/// Parses the 8-4-4-4-12 hex form. @throws std::invalid_argument naming the text.
Uuid parse_uuid(const std::string& text);
bool is_zero(const Uuid& uuid);

}  // namespace graspga::dds
