#pragma once
/// @file
/// The k nearest neighbours of every point of a point set (Euclidean, in 3D), found with a
/// uniform grid: the neighbourhood moves of the "explore" search.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace graspga {

/// Row-major N x k table: row i holds the k points nearest to point i (never i itself),
/// nearest first, ties broken by the lower index, so the table is fully deterministic.
class NeighbourTable {
 public:
  /// @param positions  3 x N, N >= 2, finite.
  /// @param k          neighbours per point; clamped to N - 1.
  /// @throws std::invalid_argument for N < 2, k < 1 or non-finite coordinates.
  NeighbourTable(const Eigen::Matrix3Xd& positions, int k);

  int k() const { return k_; }
  Eigen::Index size() const { return size_; }
  /// The j-th nearest neighbour of point i (j < k()).
  std::int32_t neighbour(Eigen::Index i, int j) const {
    return table_[static_cast<std::size_t>(i) * static_cast<std::size_t>(k_) +
                  static_cast<std::size_t>(j)];
  }

 private:
  Eigen::Index size_ = 0;
  int k_ = 0;
  std::vector<std::int32_t> table_;
};

}  // namespace graspga
