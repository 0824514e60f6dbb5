#pragma once
/// @file
/// Inward normals for a bare point cloud by CGAL's point set processing: the reference that
/// estimate_inward_normals() (core/geometry/normal_estimation.h), which serves every caller, is
/// checked and measured against (graspga's normals before it, and 8-10 times slower).

#include <Eigen/Core>

namespace graspga {

/// Estimates a unit normal per point and orients all of them into the object.
///
/// Exact duplicates are estimated once and share the normal (jet fitting cannot fit a
/// neighbourhood of identical points).
/// 1. Direction: CGAL::jet_estimate_normals (a quadric fitted to the `neighbors` nearest
///    points); CGAL::pca_estimate_normals when fewer than 6 points are available per
///    neighbourhood, the least a quadric fit needs.
/// 2. Consistent orientation: CGAL::mst_orient_normals propagates one orientation over a
///    minimum spanning tree of the k-nearest-neighbour graph.
/// 3. Inward: the oriented normals are flipped together if they point away from the centroid c
///    on the whole, i.e. if sum_i dot(n_i, p_i - c) > 0. A point the tree did not reach (a
///    separate cluster) is oriented by itself with the same rule: dot(n_i, p_i - c) <= 0.
/// The global rule of step 3 only needs the surface to face away from c on the whole, which
/// holds for convex and star-shaped objects and also for a torus. The per-point rule is right
/// only where the surface itself faces away from c: unreached points on the inner side of a
/// torus, inside a cup or in a concavity of a badly non-convex cloud get outward normals.
///
/// @param[in] positions  3 x N points, N >= kMinimumPoints, all finite.
/// @param[in] neighbors  neighbourhood size k for fitting and orientation, at least 3; capped
///                       at the number of distinct positions.
/// @return 3 x N unit inward normals, column i for point i.
/// @throws std::invalid_argument for fewer than 4 points or fewer than 4 distinct positions,
///         non-finite points (via validate_positions()), neighbors < 3, or a point whose
///         neighbourhood is so degenerate that no normal comes out.
Eigen::Matrix3Xd estimate_inward_normals_cgal(const Eigen::Matrix3Xd& positions,
                                              int neighbors = 18);

}  // namespace graspga
