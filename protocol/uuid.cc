#include "protocol/uuid.h"

#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>

namespace graspga::dds {

Uuid make_uuid() {
  static thread_local std::random_device device;
  Uuid uuid;
  for (std::size_t i = 0; i < uuid.size(); i += 4) {
    const std::uint32_t bits = device();
    for (std::size_t k = 0; k < 4; ++k) uuid[i + k] = static_cast<std::uint8_t>(bits >> (8 * k));
  }
  uuid[6] = static_cast<std::uint8_t>((uuid[6] & 0x0F) | 0x40);  // version 4
  uuid[8] = static_cast<std::uint8_t>((uuid[8] & 0x3F) | 0x80);  // RFC 4122 variant
  return uuid;
}

std::string to_string(const Uuid& uuid) {
  std::string text;
  char byte[3];
  for (std::size_t i = 0; i < uuid.size(); ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) text += '-';
    std::snprintf(byte, sizeof byte, "%02x", uuid[i]);
    text += byte;
  }
  return text;
}

Uuid parse_uuid(const std::string& text) {
  Uuid uuid{};
  std::size_t byte = 0;
  std::string hex;
  for (char c : text) {
    if (c == '-') continue;
    hex += c;
  }
  if (hex.size() != 32 || text.size() != 36) {
    throw std::invalid_argument("'" + text + "' is not a UUID (8-4-4-4-12 hex digits)");
  }
  for (; byte < 16; ++byte) {
    char* end = nullptr;
    const std::string pair = hex.substr(2 * byte, 2);
    const long value = std::strtol(pair.c_str(), &end, 16);
    if (*end != '\0') throw std::invalid_argument("'" + text + "' is not a UUID (bad hex digit)");
    uuid[byte] = static_cast<std::uint8_t>(value);
  }
  return uuid;
}

bool is_zero(const Uuid& uuid) {
  for (auto b : uuid)
    if (b != 0) return false;
  return true;
}

}  // namespace graspga::dds
