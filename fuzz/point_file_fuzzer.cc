// libFuzzer target: the point-file parser (PLY ascii and binary, text) on arbitrary bytes, then
// the checks every point file goes through before it becomes a point set.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "core/geometry/point_set.h"
#include "io/point_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const graspga::PointFile file = graspga::parse_point_file(bytes, "fuzz");
    graspga::validate_positions(file.positions, "fuzz");
    if (file.has_normals) graspga::normalized_normals(file.normals, "fuzz");
  } catch (const std::invalid_argument&) {
    // Rejected with a message: what a bad file must get.
  }
  return 0;
}
