#include "core/point_neighbours.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace graspga {

namespace {

constexpr int kAxisBits = 21;  // cell coordinates per axis in a 64-bit key
constexpr std::int64_t kAxisCells = std::int64_t{1} << kAxisBits;
constexpr double kTargetOccupancy = 4.0;  // points per occupied cell the grid is sized for

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(z) << (2 * kAxisBits)) |
         (static_cast<std::uint64_t>(y) << kAxisBits) | static_cast<std::uint64_t>(x);
}

}  // namespace

NeighbourTable::NeighbourTable(const Eigen::Matrix3Xd& positions, int k) : positions_(positions) {
  const Eigen::Index n = positions.cols();
  if (n < 2) {
    throw std::invalid_argument("neighbour table needs at least 2 points, got " +
                                std::to_string(n));
  }
  if (k < 1) throw std::invalid_argument("neighbour count " + std::to_string(k) + " is below 1");
  if (!positions.allFinite()) {
    throw std::invalid_argument("neighbour table: a point has a non-finite coordinate");
  }
  k_ = static_cast<int>(std::min<Eigen::Index>(k, n - 1));
  lo_ = positions.rowwise().minCoeff();
  const Eigen::Vector3d extent = positions.rowwise().maxCoeff() - lo_;
  const double largest = extent.maxCoeff();
  if (!(largest > 0.0)) {
    cell_ = 1.0;  // all points coincide: one cell
  } else {
    // Start from a volume filling of the bounding box, then shrink as for a surface (points
    // per cell ~ cell^2) until occupied cells hold about kTargetOccupancy points.
    const Eigen::Vector3d padded = extent.cwiseMax(1e-9 * largest);
    cell_ = std::cbrt(padded.prod() * kTargetOccupancy / static_cast<double>(n));
    cell_ = std::max(cell_, largest / static_cast<double>(kAxisCells - 1));
  }

  std::vector<std::pair<std::uint64_t, std::int32_t>> keyed(static_cast<std::size_t>(n));
  for (int pass = 0;; ++pass) {
    for (Eigen::Index i = 0; i < n; ++i) {
      keyed[static_cast<std::size_t>(i)] = {cell_key(i), static_cast<std::int32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    std::size_t occupied = 0;
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      occupied += i == 0 || keyed[i].first != keyed[i - 1].first;
    }
    const double occupancy = static_cast<double>(n) / static_cast<double>(occupied);
    const double smaller = cell_ / std::sqrt(occupancy / kTargetOccupancy);
    if (pass == 4 || occupancy <= 2.0 * kTargetOccupancy || !(largest > 0.0) ||
        smaller < largest / static_cast<double>(kAxisCells - 1)) {
      break;
    }
    cell_ = smaller;
  }
  members_.resize(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    members_[i] = keyed[i].second;
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      keys_.push_back(keyed[i].first);
      starts_.push_back(static_cast<std::int32_t>(i));
    }
  }
  starts_.push_back(static_cast<std::int32_t>(keyed.size()));
  row_of_.assign(static_cast<std::size_t>(n), -1);
}

std::uint64_t NeighbourTable::cell_key(Eigen::Index i) const {
  std::int64_t c[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<std::int64_t>((positions_(a, i) - lo_(a)) / cell_),
                      std::int64_t{0}, kAxisCells - 1);
  }
  return pack(c[0], c[1], c[2]);
}

std::int32_t NeighbourTable::neighbour(Eigen::Index i, int j) {
  if (row_of_[static_cast<std::size_t>(i)] < 0) compute(i);
  return rows_[static_cast<std::size_t>(row_of_[static_cast<std::size_t>(i)]) *
                   static_cast<std::size_t>(k_) +
               static_cast<std::size_t>(j)];
}

void NeighbourTable::compute(Eigen::Index i) {
  const std::uint64_t key = cell_key(i);
  const auto mask = static_cast<std::uint64_t>(kAxisCells - 1);
  const auto cx = static_cast<std::int64_t>(key & mask);
  const auto cy = static_cast<std::int64_t>((key >> kAxisBits) & mask);
  const auto cz = static_cast<std::int64_t>(key >> (2 * kAxisBits));
  candidates_.clear();
  // Grow the cube of cells ring by ring; after ring r every point within r * cell of point i
  // has been seen, so stop once k candidates lie strictly within that radius. Where the cube
  // outgrows the occupied cells (isolated points, far clusters) compare with every point.
  const double cells_budget = 8.0 * static_cast<double>(keys_.size()) + 125.0;
  bool brute_force = false;
  for (std::int64_t r = 0;; ++r) {
    const double side = static_cast<double>(2 * r + 1);
    if (side * side * side > cells_budget) {
      brute_force = true;
      break;
    }
    for (std::int64_t z = cz - r; z <= cz + r; ++z) {
      if (z < 0 || z >= kAxisCells) continue;
      for (std::int64_t y = cy - r; y <= cy + r; ++y) {
        if (y < 0 || y >= kAxisCells) continue;
        const bool face = std::abs(z - cz) == r || std::abs(y - cy) == r;
        for (std::int64_t x = cx - r; x <= cx + r;
             x += face ? 1 : 2 * std::max<std::int64_t>(r, 1)) {
          if (x < 0 || x >= kAxisCells) continue;
          const std::uint64_t cell = pack(x, y, z);
          const auto found = std::lower_bound(keys_.begin(), keys_.end(), cell);
          if (found == keys_.end() || *found != cell) continue;
          const auto c = static_cast<std::size_t>(found - keys_.begin());
          for (std::int32_t m = starts_[c]; m < starts_[c + 1]; ++m) {
            const std::int32_t other = members_[static_cast<std::size_t>(m)];
            if (other == i) continue;
            candidates_.emplace_back((positions_.col(other) - positions_.col(i)).squaredNorm(),
                                     other);
          }
        }
      }
    }
    if (static_cast<int>(candidates_.size()) < k_) continue;
    std::nth_element(candidates_.begin(), candidates_.begin() + (k_ - 1), candidates_.end());
    const double covered = static_cast<double>(r) * cell_;
    if (candidates_[static_cast<std::size_t>(k_ - 1)].first < covered * covered) break;
  }
  if (brute_force) {
    candidates_.clear();
    for (Eigen::Index other = 0; other < size(); ++other) {
      if (other == i) continue;
      candidates_.emplace_back((positions_.col(other) - positions_.col(i)).squaredNorm(),
                               static_cast<std::int32_t>(other));
    }
  }
  std::partial_sort(candidates_.begin(), candidates_.begin() + k_, candidates_.end());
  row_of_[static_cast<std::size_t>(i)] =
      static_cast<std::int32_t>(rows_.size() / static_cast<std::size_t>(k_));
  for (int j = 0; j < k_; ++j) rows_.push_back(candidates_[static_cast<std::size_t>(j)].second);
}

}  // namespace graspga
