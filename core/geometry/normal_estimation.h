#pragma once
/// @file
/// Inward normals for a bare point cloud: principal components of each point's k nearest
/// neighbours, oriented consistently over a minimum spanning tree of the neighbour graph, on
/// every core.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace graspga {

/// The distinct positions of a point set: `first` holds the index of the first occurrence of
/// each, in Z-order (Morton order of the positions quantized over their bounding box: near in
/// space, near in the list), `of_point[i]` the index into `first` of point i's.
struct DistinctPositions {
  std::vector<Eigen::Index> first;
  std::vector<std::size_t> of_point;
};

/// Groups the points of `positions` (3 x N) by exact equality of their coordinates.
DistinctPositions distinct_positions(const Eigen::Matrix3Xd& positions);

/// The checks every normal estimator makes, then distinct_positions().
/// @throws std::invalid_argument for fewer than 4 points or fewer than 4 distinct positions,
///         non-finite points, or neighbors < 3 (the messages estimate_inward_normals() names).
DistinctPositions checked_distinct_positions(const Eigen::Matrix3Xd& positions, int neighbors);

/// Estimates a unit normal per point and orients all of them into the object.
///
/// Exact duplicates are estimated once and share the normal.
/// 1. Direction: the eigenvector of the smallest eigenvalue of the covariance of the point and
///    its `neighbors` nearest points (PCA, as in Hoppe et al. 1992).
/// 2. Consistent orientation: Prim's minimum spanning tree of the graph joining each point to
///    its 6 nearest (both ways), weighted 1 - |dot(n_i, n_j)|; each tree edge flips the child
///    to agree with its parent. A point set in separate clusters has one tree per cluster.
/// 3. Inward: the normals of each tree are flipped together if they point away from the
///    centroid c of the whole cloud on the whole, i.e. if sum_i dot(n_i, p_i - c) > 0.
/// The rule of step 3 only needs each tree's surface to face away from c on the whole, which
/// holds for convex and star-shaped objects and for a torus; a cluster on the inner side of a
/// torus or inside a cup, apart from the rest, gets outward normals.
///
/// The result does not depend on `threads`.
///
/// @param[in] positions  3 x N points, N >= kMinimumPoints, all finite.
/// @param[in] neighbors  neighbours k of each point in its fit, at least 3; capped at the
///                       number of distinct positions minus one.
/// @param[in] threads    worker threads; 0: one per core.
/// @return 3 x N unit inward normals, column i for point i.
/// @throws std::invalid_argument for fewer than 4 points or fewer than 4 distinct positions,
///         non-finite points (via validate_positions()), neighbors < 3, or a point whose
///         neighbourhood is collinear, so that no normal comes out.
Eigen::Matrix3Xd estimate_inward_normals(const Eigen::Matrix3Xd& positions, int neighbors = 18,
                                         int threads = 0);

}  // namespace graspga
