// libFuzzer target: the mesh loading path, load_object() on a file, as graspga-offline and the
// server's readers take it. The first byte picks the file's extension (which decides the
// reader), the rest is the file.
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/common/random.h"
#include "io/object_source.h"

namespace {

const std::array<const char*, 9> kExtensions = {".obj",  ".stl", ".ply", ".off", ".dae",
                                                ".gltf", ".glb", ".xyz", ".txt"};

std::filesystem::path scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto path = std::filesystem::temp_directory_path() /
                ("graspga-mesh-fuzzer-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path =
      (scratch_dir() / (std::string("object") + kExtensions[data[0] % kExtensions.size()]))
          .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    graspga::Random rng(1);
    graspga::load_object(path, 64, rng);
  } catch (const std::invalid_argument&) {
    // Rejected with a message.
  }
  return 0;
}
