// Hands by name or file: bundled hands are shared, files are read once per call.
#include "io/hand_file.h"

#include <filesystem>

#include "hand/model/bundled_hands.h"
#include "io/file_bytes.h"

namespace graspga {

std::shared_ptr<const hand::HandModel> load_hand(const std::string& name_or_path) {
  const std::filesystem::path path(name_or_path);
  const std::string extension = path.extension().string();
  if (extension != ".yaml" && extension != ".yml") {
    // Bundled hands live as long as the program: a shared pointer that owns nothing.
    return std::shared_ptr<const hand::HandModel>(std::shared_ptr<void>(),
                                                  &hand::bundled_hand(name_or_path));
  }
  std::string description_text, urdf_text;
  try {
    description_text = read_file_bytes(name_or_path, "hand description");
  } catch (const std::exception& error) {
    throw hand::HandModelError(error.what());
  }
  hand::HandDescription description;
  try {
    description = hand::parse_hand_description(description_text);
  } catch (const hand::HandModelError& error) {
    throw hand::HandModelError(name_or_path + ": " + error.what());
  }
  const std::filesystem::path urdf_path = path.parent_path() / description.urdf;
  try {
    urdf_text = read_file_bytes(urdf_path.string(), "URDF of hand '" + description.name + "'");
  } catch (const std::exception& error) {
    throw hand::HandModelError(error.what());
  }
  try {
    return std::make_shared<const hand::HandModel>(urdf_text, std::move(description));
  } catch (const hand::HandModelError& error) {
    throw hand::HandModelError(urdf_path.string() + ": " + error.what());
  }
}

}  // namespace graspga
