#pragma once
/// @file
/// Meshes of the built-in objects that come from a file: read from the file once, when graspga
/// is built, and embedded in the library, so that loading a built-in object reads no file and
/// runs no mesh reader (the duck's COLLADA file took assimp about 15 ms a load).

#include "core/geometry/triangle_mesh.h"

namespace graspga {

/// The COLLADA duck of Debian's assimp-testmodels (Collada/duck.dae), exactly as load_mesh()
/// reads it (in metres: the file's `<unit meter="0.01">` applied).
TriangleMesh builtin_duck_mesh();

}  // namespace graspga
