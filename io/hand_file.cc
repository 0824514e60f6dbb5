// Hands by name or file: bundled hands are shared, files are read once per call.
#include "io/hand_file.h"

#include <filesystem>

#include "hand/model/bundled_hands.h"
#include "io/convex_hull.h"
#include "io/file_bytes.h"
#include "io/mesh_file.h"

namespace graspga {

namespace {

/// Reads a URDF's mesh beside it (a path relative to the URDF's folder, absolute, or file://)
/// as its convex hull, scaled.
hand::MeshHullLoader meshes_beside(const std::filesystem::path& urdf_folder) {
  return [urdf_folder](const std::string& filename, const Eigen::Vector3d& scale) {
    std::string name = filename;
    if (name.rfind("package://", 0) == 0) {
      throw hand::HandModelError("mesh '" + filename +
                                 "': package:// needs a ROS package path; "
                                 "give the mesh's path relative to the URDF");
    }
    if (name.rfind("file://", 0) == 0) name = name.substr(7);
    const std::filesystem::path path = std::filesystem::path(name).is_absolute()
                                           ? std::filesystem::path(name)
                                           : urdf_folder / name;
    try {
      TriangleMesh mesh = load_mesh(path.string());
      mesh.vertices = scale.asDiagonal() * mesh.vertices;
      return convex_hull(mesh.vertices, "mesh '" + path.string() + "'");
    } catch (const std::invalid_argument& error) {
      throw hand::HandModelError(error.what());
    }
  };
}

}  // namespace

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
    return std::make_shared<const hand::HandModel>(urdf_text, std::move(description),
                                                   meshes_beside(urdf_path.parent_path()));
  } catch (const hand::HandModelError& error) {
    throw hand::HandModelError(urdf_path.string() + ": " + error.what());
  }
}

}  // namespace graspga
