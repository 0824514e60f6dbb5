#include "core/geometry/point_neighbours.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/common/parallel_chunks.h"

namespace graspga {

namespace {

constexpr int kAxisBits = 21;  // cell coordinates per axis in a 64-bit key
constexpr std::int64_t kAxisCells = std::int64_t{1} << kAxisBits;
constexpr std::uint64_t kAxisMask = static_cast<std::uint64_t>(kAxisCells - 1);
constexpr double kTableOccupancy = 4.0;  // points per occupied cell NeighbourTable's grid holds
// all_nearest_neighbours() gathers the 3 x 3 x 3 cells around each occupied cell once for all
// its points. On a grid of ~8 points per occupied cell, that is about 10 occupied cells of a
// surface, 80 points, and for a point at the usual 1.5 cells from the cube's faces the 18-30
// nearest.
constexpr double kAllNearestOccupancy = 8.0;
constexpr std::size_t kCellsPerTask = 256;

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(z) << (2 * kAxisBits)) |
         (static_cast<std::uint64_t>(y) << kAxisBits) | static_cast<std::uint64_t>(x);
}

// The cell coordinates x, y, z of a key.
std::array<std::int64_t, 3> unpack(std::uint64_t key) {
  return {static_cast<std::int64_t>(key & kAxisMask),
          static_cast<std::int64_t>((key >> kAxisBits) & kAxisMask),
          static_cast<std::int64_t>(key >> (2 * kAxisBits))};
}

void validate(const Eigen::Matrix3Xd& positions, int k) {
  const Eigen::Index n = positions.cols();
  if (n < 2) {
    throw std::invalid_argument("neighbour table needs at least 2 points, got " +
                                std::to_string(n));
  }
  if (k < 1) throw std::invalid_argument("neighbour count " + std::to_string(k) + " is below 1");
  if (!positions.allFinite()) {
    throw std::invalid_argument("neighbour table: a point has a non-finite coordinate");
  }
}

// Keeps the k smallest (squared distance, index) pairs of `candidates`, sorted, in out.
void take_nearest(PointGrid::Scratch& candidates, int k, std::int32_t* out) {
  // Pairs are distinct (so are indices): the k smallest are one set, in one order.
  std::nth_element(candidates.begin(), candidates.begin() + (k - 1), candidates.end());
  std::sort(candidates.begin(), candidates.begin() + k);
  for (int j = 0; j < k; ++j) out[j] = candidates[static_cast<std::size_t>(j)].second;
}

}  // namespace

PointGrid::PointGrid(const Eigen::Matrix3Xd& positions, double target_occupancy)
    : positions_(positions) {
  const Eigen::Index n = positions.cols();
  lo_ = positions.rowwise().minCoeff();
  const Eigen::Vector3d extent = positions.rowwise().maxCoeff() - lo_;
  const double largest = extent.maxCoeff();
  if (!(largest > 0.0)) {
    cell_ = 1.0;  // all points coincide: one cell
  } else {
    // Start from a volume filling of the bounding box, then shrink as for a surface (points
    // per cell ~ cell^2) until occupied cells hold about target_occupancy points.
    const Eigen::Vector3d padded = extent.cwiseMax(1e-9 * largest);
    cell_ = std::cbrt(padded.prod() * target_occupancy / static_cast<double>(n));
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
    const double smaller = cell_ / std::sqrt(occupancy / target_occupancy);
    if (pass == 4 || occupancy <= 2.0 * target_occupancy || !(largest > 0.0) ||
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
}

std::uint64_t PointGrid::cell_key(Eigen::Index i) const {
  std::int64_t c[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<std::int64_t>((positions_(a, i) - lo_(a)) / cell_),
                      std::int64_t{0}, kAxisCells - 1);
  }
  return pack(c[0], c[1], c[2]);
}

template <class Visit>
void PointGrid::visit_shell(std::uint64_t key, std::int64_t ring, Visit&& visit) const {
  const auto [cx, cy, cz] = unpack(key);
  const auto add_row = [&](std::int64_t x0, std::int64_t x1, std::int64_t y, std::int64_t z) {
    x0 = std::max<std::int64_t>(x0, 0);
    x1 = std::min<std::int64_t>(x1, kAxisCells - 1);
    if (x0 > x1) return;
    const std::uint64_t last = pack(x1, y, z);
    // Cells of one (y, z) row are consecutive keys: one search finds the row.
    for (auto c = static_cast<std::size_t>(
             std::lower_bound(keys_.begin(), keys_.end(), pack(x0, y, z)) - keys_.begin());
         c < keys_.size() && keys_[c] <= last; ++c) {
      for (std::int32_t m = starts_[c]; m < starts_[c + 1]; ++m) {
        visit(members_[static_cast<std::size_t>(m)]);
      }
    }
  };
  for (std::int64_t z = cz - ring; z <= cz + ring; ++z) {
    if (z < 0 || z >= kAxisCells) continue;
    for (std::int64_t y = cy - ring; y <= cy + ring; ++y) {
      if (y < 0 || y >= kAxisCells) continue;
      if (std::abs(z - cz) == ring || std::abs(y - cy) == ring) {
        add_row(cx - ring, cx + ring, y, z);  // a face of the shell: the whole row
      } else {
        add_row(cx - ring, cx - ring, y, z);  // inside: only the row's two ends
        add_row(cx + ring, cx + ring, y, z);
      }
    }
  }
}

void PointGrid::nearest(Eigen::Index i, int k, Scratch& candidates, std::int32_t* out) const {
  candidates.clear();
  const std::uint64_t key = cell_key(i);
  // Grow the cube of cells ring by ring; after ring r every point within r * cell of point i
  // has been seen, so stop once k candidates lie strictly within that radius. Where the cube
  // outgrows the occupied cells (isolated points, far clusters) compare with every point.
  const double cells_budget = 8.0 * static_cast<double>(keys_.size()) + 125.0;
  for (std::int64_t r = 0;; ++r) {
    const double side = static_cast<double>(2 * r + 1);
    if (side * side * side > cells_budget) break;
    visit_shell(key, r, [&](std::int32_t other) {
      if (other != i) {
        candidates.emplace_back((positions_.col(other) - positions_.col(i)).squaredNorm(), other);
      }
    });
    if (static_cast<int>(candidates.size()) < k) continue;
    std::nth_element(candidates.begin(), candidates.begin() + (k - 1), candidates.end());
    const double covered = static_cast<double>(r) * cell_;
    if (candidates[static_cast<std::size_t>(k - 1)].first < covered * covered) {
      take_nearest(candidates, k, out);
      return;
    }
  }
  candidates.clear();
  for (Eigen::Index other = 0; other < positions_.cols(); ++other) {
    if (other == i) continue;
    candidates.emplace_back((positions_.col(other) - positions_.col(i)).squaredNorm(),
                            static_cast<std::int32_t>(other));
  }
  take_nearest(candidates, k, out);
}

NeighbourRows PointGrid::all_nearest(int k, int threads) const {
  NeighbourRows rows(static_cast<std::size_t>(positions_.cols()) * static_cast<std::size_t>(k));
  parallel_chunks(
      keys_.size(), kCellsPerTask, std::max(1, threads), [&](std::size_t first, std::size_t last) {
        Scratch candidates;
        std::vector<std::int32_t> block;
        for (std::size_t c = first; c < last; ++c) {
          // The 3 x 3 x 3 cells' points once for the cell, then, for each member, those nearer
          // than the cube's nearest face (where no cell lies beyond it, no face: nothing is
          // there): if k of them are, they are its k nearest of all, as in nearest().
          block.clear();
          for (std::int64_t r = 0; r <= 1; ++r) {
            visit_shell(keys_[c], r, [&](std::int32_t other) { block.push_back(other); });
          }
          const std::array<std::int64_t, 3> cell = unpack(keys_[c]);
          for (std::int32_t m = starts_[c]; m < starts_[c + 1]; ++m) {
            const std::int32_t i = members_[static_cast<std::size_t>(m)];
            std::int32_t* out =
                rows.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(k);
            const auto p = positions_.col(i);
            double reach = std::numeric_limits<double>::infinity();
            for (int a = 0; a < 3; ++a) {
              // Less a margin for the rounding of the cells and faces, which grows with how far
              // the points are from the origin: reach only ever errs short.
              const double margin = 1e-9 * cell_ + 1e-14 * (std::abs(p(a)) + std::abs(lo_(a)));
              const double below = cell[a] == 0
                                       ? std::numeric_limits<double>::infinity()
                                       : p(a) - (lo_(a) + static_cast<double>(cell[a] - 1) * cell_);
              const double above = lo_(a) + static_cast<double>(cell[a] + 2) * cell_ - p(a);
              reach = std::min({reach, below - margin, above - margin});
            }
            reach = reach > 0.0 ? reach * reach : 0.0;
            candidates.clear();
            for (const std::int32_t other : block) {
              const double squared = (positions_.col(other) - p).squaredNorm();
              if (squared < reach && other != i) candidates.emplace_back(squared, other);
            }
            if (static_cast<int>(candidates.size()) >= k) {
              take_nearest(candidates, k, out);
            } else {
              nearest(i, k, candidates, out);
            }
          }
        }
      });
  return rows;
}

NeighbourTable::NeighbourTable(const Eigen::Matrix3Xd& positions, int k)
    : positions_((validate(positions, k), positions)),
      k_(static_cast<int>(std::min<Eigen::Index>(k, positions.cols() - 1))),
      grid_(positions, kTableOccupancy),
      row_of_(static_cast<std::size_t>(positions.cols()), -1) {}

std::int32_t NeighbourTable::neighbour(Eigen::Index i, int j) {
  if (row_of_[static_cast<std::size_t>(i)] < 0) {
    row_of_[static_cast<std::size_t>(i)] =
        static_cast<std::int32_t>(rows_.size() / static_cast<std::size_t>(k_));
    rows_.resize(rows_.size() + static_cast<std::size_t>(k_));
    grid_.nearest(i, k_, scratch_, rows_.data() + rows_.size() - static_cast<std::size_t>(k_));
  }
  return rows_[static_cast<std::size_t>(row_of_[static_cast<std::size_t>(i)]) *
                   static_cast<std::size_t>(k_) +
               static_cast<std::size_t>(j)];
}

NeighbourRows all_nearest_neighbours(const Eigen::Matrix3Xd& positions, int k, int threads) {
  validate(positions, k);
  const PointGrid grid(positions, kAllNearestOccupancy);
  return grid.all_nearest(static_cast<int>(std::min<Eigen::Index>(k, positions.cols() - 1)),
                          threads);
}

}  // namespace graspga
