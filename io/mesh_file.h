#pragma once
/// @file
/// Reads triangle meshes with assimp, in the formats graspga checks before assimp reads them:
/// OBJ, STL, PLY, OFF, COLLADA (.dae) and glTF (.gltf, .glb).

#include <string>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace graspga {

/// Reads every mesh of the file's scene into one TriangleMesh, in the file's own units.
/// Polygons are triangulated, identical vertices joined and node transforms applied (a COLLADA
/// scene, for instance, places and scales its meshes by its nodes and its `<unit>`). Point and
/// line primitives are dropped. The winding is kept as the file has it. assimp runs in a child
/// process (run_in_child_process()): a file that crashes or spins it is refused with a message.
/// @param path  the file.
/// @return 3 x V vertices, 3 x F faces (F >= 1).
/// @throws std::invalid_argument if the file does not exist, its extension is not one of those
///         formats, its header declares more than the file holds (PLY, OFF: checked before
///         assimp allocates for it), assimp cannot read it (the message carries assimp's) or
///         crashes or exceeds its limits on it, it
///         has no triangle faces, or validate_mesh() fails.
TriangleMesh load_mesh(const std::string& path);

/// A mesh and what its reader skipped (as PointFile::warnings: a PLY header line that is not
/// a PLY keyword).
struct MeshFile {
  TriangleMesh mesh;
  std::vector<std::string> warnings;
};

/// As load_mesh(), with the warnings. The file is opened once: every check and assimp itself
/// read the same bytes (assimp opens only the files the mesh refers to: an OBJ's materials, a
/// glTF's buffers).
MeshFile read_mesh_file(const std::string& path);

/// As read_mesh_file(), on the file's bytes, read by the caller (`path` names the format by
/// its extension, the file in messages, and the folder of the files it refers to).
MeshFile parse_mesh_file(const std::string& bytes, const std::string& path);

/// Whether assimp reads the file and finds at least one face with 3 or more corners. A PLY
/// point cloud (no `face` element) reads fine and has none.
/// @throws std::invalid_argument if the file does not exist or assimp cannot read it.
bool mesh_file_has_faces(const std::string& path);

}  // namespace graspga
