#include "io/cgal_normal_estimation.h"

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

#include "core/geometry/normal_estimation.h"
#include "core/geometry/point_set.h"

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

}  // namespace

Eigen::Matrix3Xd estimate_inward_normals_cgal(const Eigen::Matrix3Xd& positions, int neighbors) {
  const DistinctPositions distinct = checked_distinct_positions(positions, neighbors);
  const auto m = static_cast<Eigen::Index>(distinct.first.size());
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
