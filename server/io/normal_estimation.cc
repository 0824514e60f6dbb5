#include "io/normal_estimation.h"

// The only translation unit with CGAL: its headers are slow to compile.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "core/point_set.h"

namespace graspga {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
// The index survives mst_orient_normals, which reorders the range.
using Entry = std::tuple<Point, Vector, Eigen::Index>;
using PointMap = CGAL::Nth_of_tuple_property_map<0, Entry>;
using NormalMap = CGAL::Nth_of_tuple_property_map<1, Entry>;

// A quadric (jet of degree 2) has 6 coefficients to fit.
constexpr int kJetMinimumNeighbors = 6;

Eigen::Vector3d to_eigen(const Vector& v) { return {v.x(), v.y(), v.z()}; }

// Indices of the first occurrence of each distinct position, and for every point the index
// (into that list) of its copy. Jet fitting divides by the spread of a neighbourhood, which is
// zero when a point has enough exact duplicates.
struct DistinctPoints {
  std::vector<Eigen::Index> first;
  std::vector<std::size_t> of_point;
};

DistinctPoints distinct_points(const Eigen::Matrix3Xd& positions) {
  const Eigen::Index n = positions.cols();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  const auto key = [&](Eigen::Index i) {
    return std::make_tuple(positions(0, i), positions(1, i), positions(2, i));
  };
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return key(a) < key(b) || (key(a) == key(b) && a < b);
  });
  DistinctPoints distinct;
  distinct.of_point.resize(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || key(order[k]) != key(order[k - 1])) distinct.first.push_back(order[k]);
    distinct.of_point[static_cast<std::size_t>(order[k])] = distinct.first.size() - 1;
  }
  return distinct;
}

}  // namespace

Eigen::Matrix3Xd estimate_inward_normals(const Eigen::Matrix3Xd& positions, int neighbors) {
  validate_positions(positions, "point cloud for normal estimation");
  if (neighbors < 3) {
    throw std::invalid_argument("normal estimation: neighbors must be at least 3, got " +
                                std::to_string(neighbors));
  }
  const DistinctPoints distinct = distinct_points(positions);
  const auto m = static_cast<Eigen::Index>(distinct.first.size());
  if (m < kMinimumPoints) {
    throw std::invalid_argument("normal estimation: only " + std::to_string(m) +
                                (m == 1 ? " distinct position" : " distinct positions") +
                                " among " + std::to_string(positions.cols()) +
                                " points; at least " + std::to_string(kMinimumPoints) +
                                " are needed");
  }
  const auto k = static_cast<unsigned>(std::min<Eigen::Index>(neighbors, m));

  // Entry j is distinct point j, i.e. point distinct.first[j].
  std::vector<Entry> entries;
  entries.reserve(static_cast<std::size_t>(m));
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto p = positions.col(distinct.first[static_cast<std::size_t>(j)]);
    entries.emplace_back(Point(p.x(), p.y(), p.z()), Vector(0, 0, 0), j);
  }
  const auto maps = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
  if (k >= kJetMinimumNeighbors) {
    CGAL::jet_estimate_normals<CGAL::Sequential_tag>(entries, k, maps);
  } else {
    CGAL::pca_estimate_normals<CGAL::Sequential_tag>(entries, k, maps);
  }
  for (Entry& entry : entries) {
    const double norm = to_eigen(std::get<1>(entry)).norm();
    if (!std::isfinite(norm) || norm < 1e-12) {
      const Eigen::Index point = distinct.first[static_cast<std::size_t>(std::get<2>(entry))];
      throw std::invalid_argument("normal estimation: no normal for point " +
                                  std::to_string(point) + ": its neighbourhood is degenerate");
    }
    std::get<1>(entry) = std::get<1>(entry) / norm;  // mst_orient_normals needs unit normals
  }
  const auto unoriented = CGAL::mst_orient_normals(entries, k, maps);

  const Eigen::Vector3d centroid = positions.rowwise().mean();
  const auto outwardness = [&](const Entry& entry) {
    const Point& p = std::get<0>(entry);
    return to_eigen(std::get<1>(entry)).dot(Eigen::Vector3d(p.x(), p.y(), p.z()) - centroid);
  };
  double oriented_outwardness = 0.0;
  for (auto it = entries.begin(); it != unoriented; ++it) oriented_outwardness += outwardness(*it);
  const double oriented_sign = oriented_outwardness > 0.0 ? -1.0 : 1.0;

  Eigen::Matrix3Xd distinct_normals(3, m);
  for (auto it = entries.begin(); it != entries.end(); ++it) {
    const double sign = it < unoriented ? oriented_sign : (outwardness(*it) > 0.0 ? -1.0 : 1.0);
    distinct_normals.col(std::get<2>(*it)) = sign * to_eigen(std::get<1>(*it)).normalized();
  }
  Eigen::Matrix3Xd normals(3, positions.cols());
  for (Eigen::Index i = 0; i < positions.cols(); ++i) {
    normals.col(i) = distinct_normals.col(
        static_cast<Eigen::Index>(distinct.of_point[static_cast<std::size_t>(i)]));
  }
  return normals;
}

}  // namespace graspga
