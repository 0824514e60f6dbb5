#pragma once
/// @file
/// Turns an object name or file into the PointSet a grasp is planned on.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "core/random.h"

namespace graspga {

/// A point set with where it came from.
struct LoadedObject {
  std::string name;    ///< Built-in name or file stem.
  std::string source;  ///< "builtin:duck", "mesh:/path/file.obj", "points:/path/file.ply", ...
  PointSet points;     ///< Unit inward normals.
  std::string normals_origin;  ///< "mesh faces", "mesh faces (winding flipped)", "file",
                               ///< "estimated (CGAL jet + MST orientation, inward)".
};

/// Names of the built-in objects: "duck", "ellipsoid42", "torus".
std::vector<std::string> builtin_object_names();

/// Loads a built-in object or a file.
/// - A built-in name: its mesh sampled with `count` points.
/// - A mesh file assimp reads (a file with faces): its surface sampled with `count` points.
/// - A point file (PLY without faces, or text `x y z [nx ny nz]` lines, .xyz/.txt/.pts): its
///   points as they are (`count` is ignored); missing normals are estimated.
/// @throws std::invalid_argument naming the file or object and the problem (missing file,
///         unreadable format, empty mesh, zero area, fewer than 4 points, NaN/inf, zero normals).
LoadedObject load_object(const std::string& name_or_path, Eigen::Index count, Random& rng);

}  // namespace graspga
