#pragma once
/// @file
/// Triangle meshes and area-weighted random sampling of their surface.

#include <Eigen/Core>
#include <string>

#include "core/common/random.h"
#include "core/geometry/point_set.h"

namespace graspga {

/// A triangle mesh: 3 x V vertex positions and 3 x F vertex indices per face.
struct TriangleMesh {
  Eigen::Matrix3Xd vertices;  ///< 3 x V positions.
  Eigen::Matrix3Xi faces;     ///< 3 x F indices into vertices, counter-clockwise seen from outside
                              ///< when the mesh is wound outward.
};

/// Checks that `mesh` has at least one face, every face index refers to a vertex and every
/// vertex is finite. Faces of zero area are allowed.
/// @param what  name of the mesh used in messages, e.g. "object 'duck'".
/// @throws std::invalid_argument naming the problem and the first offending face or vertex.
void validate_mesh(const TriangleMesh& mesh, const std::string& what = "mesh");

/// Total area of all faces.
/// @throws std::invalid_argument if validate_mesh() fails.
double surface_area(const TriangleMesh& mesh);

/// Signed volume enclosed by the faces (divergence theorem); positive when faces wind outward.
/// Only meaningful for a closed surface: an open one gives a value that depends on the origin.
/// @throws std::invalid_argument if validate_mesh() fails.
double signed_volume(const TriangleMesh& mesh);

/// Result of sample_surface().
struct SurfaceSample {
  PointSet points;                  ///< The sampled points with unit inward normals.
  bool winding_was_inward = false;  ///< True if the mesh's faces wound inward (negative volume)
                                    ///< and face normals were therefore used as they are.
};

/// Draws `count` points uniformly over the surface area (face chosen with probability
/// proportional to its area, then a uniform point in the triangle); each point's normal is its
/// face's unit normal, oriented into the object as decided by the sign of signed_volume().
/// @param[in] mesh   the mesh; must have at least one face of non-zero area.
/// @param[in] count  number of points, at least kMinimumPoints.
/// @param[in] rng    seeded random source.
/// @param[in] what   name of the mesh used in error messages.
/// @throws std::invalid_argument for an empty mesh, zero total area, non-finite vertices,
///         face indices out of range, count < kMinimumPoints, or a mesh that encloses no
///         volume (flat or open), where inward cannot be told from outward.
SurfaceSample sample_surface(const TriangleMesh& mesh, Eigen::Index count, Random& rng,
                             const std::string& what = "mesh");

}  // namespace graspga
