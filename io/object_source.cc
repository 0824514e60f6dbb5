#include "io/object_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "core/geometry/normal_estimation.h"
#include "core/geometry/shapes.h"
#include "core/geometry/triangle_mesh.h"
#include "io/builtin_meshes.h"
#include "io/file_bytes.h"
#include "io/mesh_file.h"
#include "io/point_file.h"

namespace graspga {
namespace {

const char* const kEstimatedNormals = "estimated (PCA + MST orientation, inward)";

// Text point files are told by their extension: assimp would not read them.
bool has_text_points_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".xyz" || extension == ".txt" || extension == ".pts";
}

LoadedObject from_mesh(const TriangleMesh& mesh, std::string name, std::string source,
                       Eigen::Index count, Random& rng, const std::string& what) {
  SurfaceSample sample = sample_surface(mesh, count, rng, what);
  LoadedObject object;
  object.name = std::move(name);
  object.source = std::move(source);
  object.points = std::move(sample.points);
  object.normals_origin = sample.winding_was_inward ? "mesh faces (winding flipped)" : "mesh faces";
  return object;
}

LoadedObject from_point_file(PointFile file, std::string name, std::string source,
                             const std::string& what) {
  validate_positions(file.positions, what);
  validate_distinct_positions(file.positions, what);
  LoadedObject object;
  object.name = std::move(name);
  object.source = std::move(source);
  object.points.positions = std::move(file.positions);
  object.warnings = std::move(file.warnings);
  if (file.has_normals) {
    object.points.normals = normalized_normals(file.normals, what);
    // Scanners and MeshLab store outward normals, graspga wants inward ones: when most normals
    // point away from the centroid, the file's convention is outward and all are flipped.
    const Eigen::Vector3d centroid = object.points.positions.rowwise().mean();
    const Eigen::ArrayXd outwardness =
        ((object.points.positions.colwise() - centroid).array() * object.points.normals.array())
            .colwise()
            .sum()
            .transpose();
    const auto outward = (outwardness > 0.0).count();
    if (2 * outward > object.points.size()) {
      object.points.normals = -object.points.normals;
      object.normals_origin = "file (outward; flipped inward)";
    } else {
      object.normals_origin = "file";
    }
  } else {
    object.points.normals = estimate_inward_normals(object.points.positions);
    object.normals_origin = kEstimatedNormals;
  }
  return object;
}

// The mesh of a built-in object, by one of builtin_object_names().
TriangleMesh builtin_mesh(const std::string& name) {
  if (name == "duck") return builtin_duck_mesh();  // embedded: no file read
  if (name == "ellipsoid42") return make_ellipsoid42();
  return make_torus();
}

LoadedObject load_builtin(const std::string& name, Eigen::Index count, Random& rng) {
  return from_mesh(builtin_mesh(name), name, "builtin:" + name, count, rng,
                   "object '" + name + "'");
}

bool is_builtin(const std::string& name) {
  const auto names = builtin_object_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string builtin_list() {
  std::string list;
  for (const std::string& name : builtin_object_names()) {
    list += (list.empty() ? "" : ", ") + name;
  }
  return list;
}

}  // namespace

std::vector<std::string> builtin_object_names() { return {"duck", "ellipsoid42", "torus"}; }

LoadedObject load_object(const std::string& name_or_path, Eigen::Index count, Random& rng) {
  if (is_builtin(name_or_path)) {
    LoadedObject object = load_builtin(name_or_path, count, rng);
    validate_point_set(object.points, "object '" + name_or_path + "'");
    return object;
  }

  const std::filesystem::path path(name_or_path);
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw std::invalid_argument("unknown object '" + name_or_path + "': not a built-in (" +
                                builtin_list() + ") and no such file");
  }
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::invalid_argument("object file '" + name_or_path + "' is not a regular file");
  }
  const std::string absolute = std::filesystem::absolute(path, error).lexically_normal().string();
  const std::string name = path.stem().string();
  const std::string what = "object file '" + name_or_path + "'";

  // The file is read once here; every check and parse below works on these bytes.
  const std::string bytes = read_file_bytes(name_or_path, "object file");
  LoadedObject object;
  if (has_text_points_extension(path) ||
      (has_ply_magic(bytes) && parse_ply_counts(bytes, name_or_path).faces == 0)) {
    object =
        from_point_file(parse_point_file(bytes, name_or_path), name, "points:" + absolute, what);
  } else {
    MeshFile mesh = parse_mesh_file(bytes, name_or_path);
    object = from_mesh(mesh.mesh, name, "mesh:" + absolute, count, rng, what);
    object.warnings = std::move(mesh.warnings);
  }
  validate_point_set(object.points, what);
  return object;
}

std::optional<TriangleMesh> load_object_surface(const std::string& source) {
  const auto starts_with = [&](const char* prefix) { return source.rfind(prefix, 0) == 0; };
  if (starts_with("builtin:")) {
    const std::string name = source.substr(8);
    if (!is_builtin(name)) {
      throw std::invalid_argument("object source '" + source + "': no built-in object '" + name +
                                  "' (" + builtin_list() + ")");
    }
    return builtin_mesh(name);
  }
  if (starts_with("mesh:")) return load_mesh(source.substr(5));
  if (starts_with("points:")) return std::nullopt;
  throw std::invalid_argument("object source '" + source +
                              "': expected builtin:NAME, mesh:PATH or points:PATH");
}

}  // namespace graspga
