#pragma once
/// @file
/// The k nearest neighbours of points of a point set (Euclidean, in 3D), from a uniform grid
/// sized for surface samples: the neighbourhood moves of the "explore" search. A point's list
/// is computed on first use and kept, so a search that only moves contacts of the grasps it
/// found never pays for all N points (a 10^6-point set costs its grid and the queries made).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace graspga {

/// Neighbour lists: for point i, the k points nearest to it (never i itself), nearest first,
/// ties broken by the lower index, so the lists are fully deterministic. Not thread-safe (the
/// lists are filled in lazily).
class NeighbourTable {
 public:
  /// @param positions  3 x N, N >= 2, finite; must outlive the table.
  /// @param k          neighbours per point; clamped to N - 1.
  /// @throws std::invalid_argument for N < 2, k < 1 or non-finite coordinates.
  NeighbourTable(const Eigen::Matrix3Xd& positions, int k);

  int k() const { return k_; }
  Eigen::Index size() const { return positions_.cols(); }

  /// The j-th nearest neighbour of point i (0 <= i < size(), 0 <= j < k()).
  std::int32_t neighbour(Eigen::Index i, int j);

 private:
  std::uint64_t cell_key(Eigen::Index i) const;
  void compute(Eigen::Index i);

  const Eigen::Matrix3Xd& positions_;
  int k_ = 0;
  Eigen::Vector3d lo_;
  double cell_ = 1.0;
  std::vector<std::uint64_t> keys_;    // distinct occupied cells, ascending
  std::vector<std::int32_t> starts_;   // members of cell c: members_[starts_[c] .. starts_[c+1])
  std::vector<std::int32_t> members_;  // point indices grouped by cell, ascending within one
  std::vector<std::int32_t> row_of_;   // point -> its row in rows_, -1 until first asked for
  std::vector<std::int32_t> rows_;     // k neighbours per computed point, in the order computed
  std::vector<std::pair<double, std::int32_t>> candidates_;  // scratch
};

}  // namespace graspga
