#include "io/file_bytes.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace graspga {

std::string read_file_bytes(const std::string& path, const std::string& noun) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw std::invalid_argument(noun + " '" + path + "' does not exist");
  }
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::invalid_argument(noun + " '" + path + "' is not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument("cannot open " + noun + " '" + path + "': " + std::strerror(errno));
  }
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace graspga
