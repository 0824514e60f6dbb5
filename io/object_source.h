#pragma once
/// @file
/// Turns an object name or file into the PointSet a grasp is planned on.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/common/random.h"
#include "core/geometry/point_set.h"
#include "core/geometry/triangle_mesh.h"

namespace graspga {

/// A point set with where it came from.
struct LoadedObject {
  std::string name;    ///< Built-in name or file stem.
  std::string source;  ///< "builtin:duck", "mesh:/path/file.obj", "points:/path/file.ply", ...
  PointSet points;     ///< Unit inward normals.
  std::string normals_origin;  ///< "mesh faces", "mesh faces (winding flipped)", "file",
                               ///< "estimated (PCA + MST orientation, inward)".
  /// What the readers skipped, one sentence each naming the file (PointFile::warnings); the
  /// programs print them as warnings.
  std::vector<std::string> warnings;
};

/// Names of the built-in objects: "duck", "ellipsoid42", "torus".
std::vector<std::string> builtin_object_names();

/// Loads a built-in object or a file, reading a file once.
/// - A built-in name: its mesh sampled with `count` points.
/// - A mesh file assimp reads (a file with faces): its surface sampled with `count` points.
/// - A point file (PLY without faces, or text `x y z [nx ny nz]` lines, .xyz/.txt/.pts): its
///   points as they are (`count` is ignored); missing normals are estimated.
/// @throws std::invalid_argument naming the file or object and the problem (missing file,
///         unreadable format, empty mesh, zero area, fewer than 4 points, NaN/inf, zero normals).
LoadedObject load_object(const std::string& name_or_path, Eigen::Index count, Random& rng);

/// The surface an object's points were sampled from, for drawing it: the mesh of a built-in
/// object or of a mesh file, in the same frame and units as its points.
/// @param source  a LoadedObject::source: "builtin:NAME", "mesh:PATH" or "points:PATH".
/// @return the mesh; std::nullopt for a point file, which has no surface.
/// @throws std::invalid_argument for a source of another form or an unknown built-in, and as
///         load_mesh() does when the mesh file is gone or unreadable.
std::optional<TriangleMesh> load_object_surface(const std::string& source);

}  // namespace graspga
