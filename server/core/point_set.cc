#include "point_set.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace graspga {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& problem) {
  throw std::invalid_argument(what + ": " + problem);
}

std::string describe_column(const Eigen::Matrix3Xd& m, Eigen::Index i) {
  std::ostringstream out;
  out << "(" << m(0, i) << ", " << m(1, i) << ", " << m(2, i) << ")";
  return out.str();
}

}  // namespace

void validate_positions(const Eigen::Matrix3Xd& positions, const std::string& what) {
  if (positions.cols() < kMinimumPoints) {
    fail(what, "has " + std::to_string(positions.cols()) +
                   " points; a 4-finger grasp needs at least " + std::to_string(kMinimumPoints));
  }
  for (Eigen::Index i = 0; i < positions.cols(); ++i) {
    if (!positions.col(i).allFinite()) {
      fail(what, "position of point " + std::to_string(i) + " is not finite " +
                     describe_column(positions, i));
    }
  }
}

void validate_distinct_positions(const Eigen::Matrix3Xd& positions, const std::string& what) {
  // Two fingers on one point are one contact: a point given twice is refused, not guessed at.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(positions.cols()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  const auto key = [&](Eigen::Index i) {
    return std::make_tuple(positions(0, i), positions(1, i), positions(2, i), i);
  };
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return key(a) < key(b); });
  for (std::size_t k = 1; k < order.size(); ++k) {
    const Eigen::Index first = order[k - 1];
    const Eigen::Index second = order[k];
    if (positions.col(first) == positions.col(second)) {
      fail(what, "point " + std::to_string(second) + " duplicates point " + std::to_string(first) +
                     " at " + describe_column(positions, first) + "; remove duplicate points");
    }
  }
}

void validate_point_set(const PointSet& points, const std::string& what) {
  validate_positions(points.positions, what);
  if (points.normals.cols() != points.positions.cols()) {
    fail(what, "has " + std::to_string(points.normals.cols()) + " normals for " +
                   std::to_string(points.positions.cols()) + " points");
  }
  for (Eigen::Index i = 0; i < points.normals.cols(); ++i) {
    const auto n = points.normals.col(i);
    if (!n.allFinite()) {
      fail(what, "normal of point " + std::to_string(i) + " is not finite " +
                     describe_column(points.normals, i));
    }
    const double norm = n.norm();
    if (norm < 1e-12) fail(what, "normal of point " + std::to_string(i) + " is zero");
    if (std::abs(norm - 1.0) > 1e-6) {
      fail(what, "normal of point " + std::to_string(i) + " is not unit length (norm " +
                     std::to_string(norm) + ")");
    }
  }
}

Eigen::Matrix3Xd normalized_normals(const Eigen::Matrix3Xd& normals, const std::string& what) {
  Eigen::Matrix3Xd unit(3, normals.cols());
  for (Eigen::Index i = 0; i < normals.cols(); ++i) {
    const auto n = normals.col(i);
    if (!n.allFinite()) {
      fail(what, "normal of point " + std::to_string(i) + " is not finite " +
                     describe_column(normals, i));
    }
    const double norm = n.norm();
    if (norm < 1e-12) fail(what, "normal of point " + std::to_string(i) + " is zero");
    // Normals that are unit already are kept bit for bit, so a point set sent over the wire or
    // through a file evaluates exactly as the one it came from.
    unit.col(i) = std::abs(norm - 1.0) <= 1e-12 ? Eigen::Vector3d(n) : Eigen::Vector3d(n / norm);
  }
  return unit;
}

}  // namespace graspga
