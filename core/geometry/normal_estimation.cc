#include "core/geometry/normal_estimation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

#include "core/common/parallel_chunks.h"
#include "core/common/threads.h"
#include "core/geometry/point_neighbours.h"
#include "core/geometry/point_set.h"

namespace graspga {
namespace {

// Neighbours of a point in the orientation graph (before it is made symmetric). Hoppe's
// Riemannian graph needs only to join each point to those beside it on the surface; 6 keep it
// connected on sampled surfaces at a third of the cost of the fit's 18 (and 6 or 8 orient the
// bundled objects' normals alike: tests/io/cgal_normal_estimation_test.cc).
constexpr int kOrientationNeighbours = 6;
// A neighbourhood whose second-smallest spread is this small against its largest is a line.
constexpr double kCollinear = 1e-12;
constexpr Eigen::Index kPointsPerTask = 4096;

// Unit normal of point `self` and its k `neighbours` by PCA: their direction of least spread.
// False if they are collinear (the two least spreads both vanish against the largest).
bool pca_normal(const Eigen::Matrix3Xd& positions, const std::int32_t* neighbours, int k,
                Eigen::Index self, Eigen::Vector3d& normal) {
  Eigen::Vector3d mean = positions.col(self);
  for (int j = 0; j < k; ++j) mean += positions.col(neighbours[j]);
  mean /= static_cast<double>(k + 1);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  const auto add = [&](Eigen::Index i) {
    const Eigen::Vector3d d = positions.col(i) - mean;
    covariance.selfadjointView<Eigen::Lower>().rankUpdate(d);
  };
  add(self);
  for (int j = 0; j < k; ++j) add(neighbours[j]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance.selfadjointView<Eigen::Lower>(), Eigen::ComputeEigenvectors);
  const Eigen::Vector3d spread = solver.eigenvalues();  // ascending
  if (!(spread(1) > kCollinear * spread(2))) return false;
  normal = solver.eigenvectors().col(0).normalized();
  return normal.allFinite();
}

// The symmetric orientation graph in compressed rows: the neighbours of i are
// targets[offsets[i] .. offsets[i + 1]).
struct Graph {
  std::vector<std::int64_t> offsets;
  NeighbourRows targets;
};

Graph orientation_graph(const NeighbourRows& nearest, Eigen::Index m, int k, int kept) {
  Graph graph;
  graph.offsets.assign(static_cast<std::size_t>(m) + 1, 0);
  const auto each_edge = [&](const auto& visit) {
    for (Eigen::Index i = 0; i < m; ++i) {
      for (int j = 0; j < kept; ++j) {
        visit(static_cast<std::int32_t>(i), nearest[static_cast<std::size_t>(i * k + j)]);
      }
    }
  };
  each_edge([&](std::int32_t a, std::int32_t b) {
    ++graph.offsets[static_cast<std::size_t>(a) + 1];
    ++graph.offsets[static_cast<std::size_t>(b) + 1];
  });
  std::partial_sum(graph.offsets.begin(), graph.offsets.end(), graph.offsets.begin());
  graph.targets.resize(static_cast<std::size_t>(graph.offsets.back()));
  std::vector<std::int64_t> fill(graph.offsets.begin(), graph.offsets.end() - 1);
  each_edge([&](std::int32_t a, std::int32_t b) {
    graph.targets[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = b;
    graph.targets[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = a;
  });
  return graph;
}

// A binary min-heap of vertices keyed by weight, with decrease-key: Prim's frontier in O(m)
// memory. Ties are broken by the lower vertex, so the order is fully determined.
class VertexHeap {
 public:
  explicit VertexHeap(Eigen::Index m)
      : key_(static_cast<std::size_t>(m)), where_(static_cast<std::size_t>(m), -1) {}

  bool empty() const { return heap_.empty(); }
  bool contains(std::int32_t v) const { return where_[static_cast<std::size_t>(v)] >= 0; }
  float key(std::int32_t v) const { return key_[static_cast<std::size_t>(v)]; }

  // Inserts v with `key`, or lowers its key to `key`.
  void push_or_lower(std::int32_t v, float key) {
    auto& at = where_[static_cast<std::size_t>(v)];
    if (at < 0) {
      at = static_cast<std::int64_t>(heap_.size());
      heap_.push_back(v);
    }
    key_[static_cast<std::size_t>(v)] = key;
    up(static_cast<std::size_t>(at));
  }

  std::int32_t pop() {
    const std::int32_t top = heap_.front();
    where_[static_cast<std::size_t>(top)] = -1;
    heap_.front() = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      where_[static_cast<std::size_t>(heap_.front())] = 0;
      down(0);
    }
    return top;
  }

 private:
  bool before(std::int32_t a, std::int32_t b) const {
    const float ka = key(a), kb = key(b);
    return ka < kb || (ka == kb && a < b);
  }
  void place(std::size_t at, std::int32_t v) {
    heap_[at] = v;
    where_[static_cast<std::size_t>(v)] = static_cast<std::int64_t>(at);
  }
  void up(std::size_t at) {
    const std::int32_t v = heap_[at];
    while (at > 0) {
      const std::size_t parent = (at - 1) / 2;
      if (!before(v, heap_[parent])) break;
      place(at, heap_[parent]);
      at = parent;
    }
    place(at, v);
  }
  void down(std::size_t at) {
    const std::int32_t v = heap_[at];
    for (;;) {
      std::size_t child = 2 * at + 1;
      if (child >= heap_.size()) break;
      if (child + 1 < heap_.size() && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], v)) break;
      place(at, heap_[child]);
      at = child;
    }
    place(at, v);
  }

  std::vector<float> key_;
  std::vector<std::int64_t> where_;
  std::vector<std::int32_t> heap_;
};

// Orients `normals` (3 x m, unit) consistently along a minimum spanning forest of `graph`
// and then inward, tree by tree (steps 2 and 3 of estimate_inward_normals()).
void orient(const Eigen::Matrix3Xd& positions, const Graph& graph, int threads,
            Eigen::Matrix3Xd& normals) {
  const Eigen::Index m = positions.cols();
  // The edge weights, on every core; flips do not change them.
  std::vector<float, UninitializedAllocator<float>> weights(graph.targets.size());
  parallel_chunks(m, kPointsPerTask, threads, [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index v = begin; v < end; ++v) {
      for (std::int64_t e = graph.offsets[static_cast<std::size_t>(v)];
           e < graph.offsets[static_cast<std::size_t>(v) + 1]; ++e) {
        weights[static_cast<std::size_t>(e)] = static_cast<float>(
            1.0 -
            std::abs(normals.col(v).dot(normals.col(graph.targets[static_cast<std::size_t>(e)]))));
      }
    }
  });
  const Eigen::Vector3d centroid = positions.rowwise().mean();
  std::vector<char> done(static_cast<std::size_t>(m), 0);
  std::vector<std::int32_t> parent(static_cast<std::size_t>(m), -1);
  std::vector<std::int32_t> tree;
  VertexHeap frontier(m);
  for (Eigen::Index root = 0; root < m; ++root) {
    if (done[static_cast<std::size_t>(root)]) continue;
    tree.clear();
    frontier.push_or_lower(static_cast<std::int32_t>(root), 0.0f);
    while (!frontier.empty()) {
      const std::int32_t v = frontier.pop();
      done[static_cast<std::size_t>(v)] = 1;
      tree.push_back(v);
      const std::int32_t from = parent[static_cast<std::size_t>(v)];
      if (from >= 0 && normals.col(v).dot(normals.col(from)) < 0.0) normals.col(v) *= -1.0;
      for (std::int64_t e = graph.offsets[static_cast<std::size_t>(v)];
           e < graph.offsets[static_cast<std::size_t>(v) + 1]; ++e) {
        const std::int32_t w = graph.targets[static_cast<std::size_t>(e)];
        if (done[static_cast<std::size_t>(w)]) continue;
        const float weight = weights[static_cast<std::size_t>(e)];
        if (!frontier.contains(w) || weight < frontier.key(w)) {
          frontier.push_or_lower(w, weight);
          parent[static_cast<std::size_t>(w)] = v;
        }
      }
    }
    double outwardness = 0.0;
    for (const std::int32_t v : tree) {
      outwardness += normals.col(v).dot(positions.col(v) - centroid);
    }
    if (outwardness > 0.0) {
      for (const std::int32_t v : tree) normals.col(v) *= -1.0;
    }
  }
}

}  // namespace

DistinctPositions distinct_positions(const Eigen::Matrix3Xd& positions) {
  const Eigen::Index n = positions.cols();
  // Morton (Z-order) codes of the positions quantized to 2^21 steps of the bounding box: in
  // their order, points near in space are near in memory, which the neighbour queries, fits
  // and spanning tree that follow need (a scan comes in any order, a sampled mesh in random
  // order). Equal positions share a code, so they end up side by side.
  const Eigen::Vector3d lo =
      n > 0 ? Eigen::Vector3d(positions.rowwise().minCoeff()) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d extent =
      n > 0 ? Eigen::Vector3d(positions.rowwise().maxCoeff() - lo) : Eigen::Vector3d::Zero();
  const double largest = extent.maxCoeff();
  const double scale = largest > 0.0 ? static_cast<double>((1 << 21) - 1) / largest : 0.0;
  const auto spread = [](std::uint64_t v) {  // the 21 bits of v, two zero bits between each
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  std::vector<std::pair<std::uint64_t, Eigen::Index>> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const auto q = static_cast<std::uint64_t>((positions(a, i) - lo(a)) * scale);
      code |= spread(q) << a;
    }
    order[static_cast<std::size_t>(i)] = {code, i};
  }
  const auto key = [&](Eigen::Index i) {
    return std::make_tuple(positions(0, i), positions(1, i), positions(2, i));
  };
  std::sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return key(a.second) < key(b.second) || (key(a.second) == key(b.second) && a.second < b.second);
  });
  DistinctPositions distinct;
  distinct.of_point.resize(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Eigen::Index i = order[k].second;
    if (k == 0 || key(i) != key(order[k - 1].second)) distinct.first.push_back(i);
    distinct.of_point[static_cast<std::size_t>(i)] = distinct.first.size() - 1;
  }
  return distinct;
}

DistinctPositions checked_distinct_positions(const Eigen::Matrix3Xd& positions, int neighbors) {
  validate_positions(positions, "point cloud for normal estimation");
  if (neighbors < 3) {
    throw std::invalid_argument("normal estimation: neighbors must be at least 3, got " +
                                std::to_string(neighbors));
  }
  const DistinctPositions distinct = distinct_positions(positions);
  const auto m = static_cast<Eigen::Index>(distinct.first.size());
  if (m < kMinimumPoints) {
    throw std::invalid_argument("normal estimation: only " + std::to_string(m) +
                                (m == 1 ? " distinct position" : " distinct positions") +
                                " among " + std::to_string(positions.cols()) +
                                " points; at least " + std::to_string(kMinimumPoints) +
                                " are needed");
  }
  return distinct;
}

Eigen::Matrix3Xd estimate_inward_normals(const Eigen::Matrix3Xd& positions, int neighbors,
                                         int threads) {
  const DistinctPositions distinct = checked_distinct_positions(positions, neighbors);
  const auto m = static_cast<Eigen::Index>(distinct.first.size());
  Eigen::Matrix3Xd unique(3, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    unique.col(j) = positions.col(distinct.first[static_cast<std::size_t>(j)]);
  }
  const int workers = resolve_threads(threads);
  const int k = static_cast<int>(std::min<Eigen::Index>(neighbors, m - 1));
  const NeighbourRows nearest = all_nearest_neighbours(unique, k, workers);

  Eigen::Matrix3Xd normals(3, m);
  std::atomic<Eigen::Index> degenerate{m};
  parallel_chunks(m, kPointsPerTask, workers, [&](Eigen::Index begin, Eigen::Index end) {
    Eigen::Vector3d normal;
    for (Eigen::Index j = begin; j < end; ++j) {
      if (pca_normal(unique, nearest.data() + j * k, k, j, normal)) {
        normals.col(j) = normal;
      } else {
        Eigen::Index seen = degenerate.load();
        while (j < seen && !degenerate.compare_exchange_weak(seen, j)) {
        }
      }
    }
  });
  if (degenerate.load() < m) {
    const Eigen::Index point = distinct.first[static_cast<std::size_t>(degenerate.load())];
    throw std::invalid_argument("normal estimation: no normal for point " + std::to_string(point) +
                                ": its neighbourhood is degenerate (collinear)");
  }
  orient(unique, orientation_graph(nearest, m, k, std::min(k, kOrientationNeighbours)), workers,
         normals);

  Eigen::Matrix3Xd result(3, positions.cols());
  for (Eigen::Index i = 0; i < positions.cols(); ++i) {
    result.col(i) =
        normals.col(static_cast<Eigen::Index>(distinct.of_point[static_cast<std::size_t>(i)]));
  }
  return result;
}

}  // namespace graspga
