// libFuzzer target: the command-line option parsers of graspga-offline and graspga-server.
// The first byte picks the parser; the rest is the arguments, one per line.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/offline_options.h"
#include "server/server_options.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool server = data[0] % 2 == 1;
  std::vector<std::string> arguments(1);
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == '\n') {
      arguments.emplace_back();
    } else {
      arguments.back().push_back(static_cast<char>(data[i]));
    }
  }
  try {
    if (server) {
      bool help = false;
      graspga::dds::parse_server_options(arguments, help);
    } else {
      graspga::parse_offline_options(arguments);
    }
  } catch (const std::invalid_argument&) {
    // A usage error naming the argument (UsageError and FieldError are invalid_arguments).
  }
  return 0;
}
