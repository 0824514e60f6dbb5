#include "core/point_neighbours.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace graspga {

NeighbourTable::NeighbourTable(const Eigen::Matrix3Xd& positions, int k) {
  const Eigen::Index n = positions.cols();
  if (n < 2) {
    throw std::invalid_argument("neighbour table needs at least 2 points, got " +
                                std::to_string(n));
  }
  if (k < 1) throw std::invalid_argument("neighbour count " + std::to_string(k) + " is below 1");
  if (!positions.allFinite()) {
    throw std::invalid_argument("neighbour table: a point has a non-finite coordinate");
  }
  size_ = n;
  k_ = static_cast<int>(std::min<Eigen::Index>(k, n - 1));

  // A grid of about 2 points a cell over the bounding box (flat boxes get at least one cell).
  const Eigen::Vector3d lo = positions.rowwise().minCoeff();
  const Eigen::Vector3d extent = (positions.rowwise().maxCoeff() - lo).cwiseMax(1e-300);
  const double diagonal = extent.norm();
  double cell = std::cbrt(extent.prod() * 2.0 / static_cast<double>(n));
  if (!(cell > 1e-9 * diagonal)) cell = diagonal / std::cbrt(static_cast<double>(n));
  if (!(cell > 0.0)) cell = 1.0;  // all points coincide: one cell
  Eigen::Array3i cells;
  for (int a = 0; a < 3; ++a) {
    cells(a) = static_cast<int>(std::min(1024.0, std::floor(extent(a) / cell) + 1.0));
  }
  const auto cell_of = [&](Eigen::Index i, int axis) {
    const int c = static_cast<int>((positions(axis, i) - lo(axis)) / cell);
    return std::clamp(c, 0, cells(axis) - 1);
  };
  const auto flat = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(cells(1)) +
            static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(cells(0)) +
           static_cast<std::size_t>(x);
  };
  // Counting sort of the points into cells.
  const std::size_t total = static_cast<std::size_t>(cells(0)) *
                            static_cast<std::size_t>(cells(1)) * static_cast<std::size_t>(cells(2));
  std::vector<std::int32_t> start(total + 1, 0);
  std::vector<std::int32_t> members(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    ++start[flat(cell_of(i, 0), cell_of(i, 1), cell_of(i, 2)) + 1];
  for (std::size_t c = 0; c < total; ++c) start[c + 1] += start[c];
  {
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (Eigen::Index i = 0; i < n; ++i) {
      members[static_cast<std::size_t>(fill[flat(cell_of(i, 0), cell_of(i, 1), cell_of(i, 2))]++)] =
          static_cast<std::int32_t>(i);
    }
  }

  table_.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(k_));
  std::vector<std::pair<double, std::int32_t>> candidates;
  const int max_ring = std::max({cells(0), cells(1), cells(2)});
  for (Eigen::Index i = 0; i < n; ++i) {
    const int cx = cell_of(i, 0), cy = cell_of(i, 1), cz = cell_of(i, 2);
    candidates.clear();
    // Grow the cube of cells ring by ring; after ring r every point within r * cell of point i
    // has been seen, so stop once k candidates lie within that radius.
    for (int r = 0; r <= max_ring; ++r) {
      for (int z = cz - r; z <= cz + r; ++z) {
        if (z < 0 || z >= cells(2)) continue;
        for (int y = cy - r; y <= cy + r; ++y) {
          if (y < 0 || y >= cells(1)) continue;
          for (int x = cx - r; x <= cx + r; ++x) {
            if (x < 0 || x >= cells(0)) continue;
            if (std::max({std::abs(x - cx), std::abs(y - cy), std::abs(z - cz)}) != r) continue;
            const std::size_t c = flat(x, y, z);
            for (std::int32_t m = start[c]; m < start[c + 1]; ++m) {
              const std::int32_t j = members[static_cast<std::size_t>(m)];
              if (j == i) continue;
              candidates.emplace_back((positions.col(j) - positions.col(i)).squaredNorm(), j);
            }
          }
        }
      }
      if (static_cast<int>(candidates.size()) < k_) continue;
      std::nth_element(candidates.begin(), candidates.begin() + (k_ - 1), candidates.end());
      const double covered = static_cast<double>(r) * cell;
      if (candidates[static_cast<std::size_t>(k_ - 1)].first < covered * covered) break;
    }
    std::partial_sort(candidates.begin(), candidates.begin() + k_, candidates.end());
    for (int j = 0; j < k_; ++j) {
      table_[static_cast<std::size_t>(i * k_ + j)] = candidates[static_cast<std::size_t>(j)].second;
    }
  }
}

}  // namespace graspga
