#pragma once
/// @file
/// The k nearest neighbours of points of a point set (Euclidean, in 3D), from a uniform grid
/// sized for surface samples: the neighbourhood moves of the "explore" and "climb" searches
/// (NeighbourTable, lazily) and the neighbourhoods of normal estimation (all of them at once,
/// on every core).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace graspga {

/// An allocator that leaves new elements of trivial type uninitialized: big scratch arrays
/// filled on several threads are then first touched (paged in) by those threads, not zeroed
/// on one beforehand.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) {}  // NOLINT: as std::allocator
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// k neighbour indices per point, row i for point i (see PointGrid::all_nearest).
using NeighbourRows = std::vector<std::int32_t, UninitializedAllocator<std::int32_t>>;

/// A uniform grid of cubic cells over a point set, sized so that occupied cells of surface
/// samples hold about a given number of points, and k-nearest-neighbour queries on it. Immutable
/// once built: queries from several threads are safe, each with its own scratch.
class PointGrid {
 public:
  /// Candidate (squared distance, index) pairs; reused between queries.
  using Scratch = std::vector<std::pair<double, std::int32_t>>;

  /// @param positions         3 x N, N >= 2, finite (the caller checks); must outlive the grid.
  /// @param target_occupancy  points per occupied cell the grid is sized for.
  PointGrid(const Eigen::Matrix3Xd& positions, double target_occupancy);

  /// Writes the k points nearest to point i (never i itself) to out[0 .. k), nearest first,
  /// ties broken by the lower index. 1 <= k < N.
  void nearest(Eigen::Index i, int k, Scratch& scratch, std::int32_t* out) const;

  /// The same lists for every point, row i (k entries) for point i, computed cell by cell on
  /// `threads` threads; the result does not depend on the thread count.
  NeighbourRows all_nearest(int k, int threads) const;

 private:
  std::uint64_t cell_key(Eigen::Index i) const;
  /// Calls visit(index) for each member of the cells exactly `ring` cells (Chebyshev) from the
  /// cell `key`: the shell of the cube of 2 ring + 1 cells a side.
  template <class Visit>
  void visit_shell(std::uint64_t key, std::int64_t ring, Visit&& visit) const;

  const Eigen::Matrix3Xd& positions_;
  Eigen::Vector3d lo_;
  double cell_ = 1.0;
  std::vector<std::uint64_t> keys_;    // distinct occupied cells, ascending
  std::vector<std::int32_t> starts_;   // members of cell c: members_[starts_[c] .. starts_[c+1])
  std::vector<std::int32_t> members_;  // point indices grouped by cell, ascending within one
};

/// Neighbour lists: for point i, the k points nearest to it (never i itself), nearest first,
/// ties broken by the lower index, so the lists are fully deterministic. A point's list is
/// computed on first use and kept, so a search that only moves contacts of the grasps it found
/// never pays for all N points (a 10^6-point set costs its grid and the queries made). Not
/// thread-safe (the lists are filled in lazily).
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
  const Eigen::Matrix3Xd& positions_;
  int k_ = 0;
  PointGrid grid_;
  std::vector<std::int32_t> row_of_;  // point -> its row in rows_, -1 until first asked for
  std::vector<std::int32_t> rows_;    // k neighbours per computed point, in the order computed
  PointGrid::Scratch scratch_;
};

/// The k nearest neighbours of every point (see PointGrid::all_nearest), k clamped to N - 1.
/// @throws std::invalid_argument as NeighbourTable.
NeighbourRows all_nearest_neighbours(const Eigen::Matrix3Xd& positions, int k, int threads);

}  // namespace graspga
