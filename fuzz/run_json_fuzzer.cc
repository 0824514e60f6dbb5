// libFuzzer target: the graspga.run/1 reader (what `graspga import` reads). A record it accepts
// must be written and read back unchanged.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "io/run_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  graspga::RunRecord record;
  try {
    record = graspga::run_from_json(text, "fuzz");
  } catch (const std::invalid_argument&) {
    return 0;  // rejected with a message
  }
  const nlohmann::json written = graspga::run_to_json(record);
  if (graspga::run_to_json(graspga::run_from_json(written.dump(), "fuzz")) != written) {
    __builtin_trap();  // a record that does not survive writing and reading
  }
  return 0;
}
