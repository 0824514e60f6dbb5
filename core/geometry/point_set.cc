#include "point_set.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "core/common/number_text.h"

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

// The bits of a coordinate, with -0.0 as 0.0 (they compare equal).
std::uint64_t coordinate_bits(double value) {
  std::uint64_t bits = 0;
  if (value != 0.0) std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// Whether two points share a position, by an open-addressing hash table of the point indices:
// O(N) expected, against the sort's O(N log N) with its scattered comparisons (a 10^6-point
// goal spent ~150 ms here). Only a "yes" needs the sort, for its message.
bool any_duplicate_position(const Eigen::Matrix3Xd& positions) {
  const auto n = static_cast<std::size_t>(positions.cols());
  std::size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  std::vector<std::int32_t> slots(capacity, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = positions.col(static_cast<Eigen::Index>(i));
    std::uint64_t h = coordinate_bits(p.x()) * 0x9E3779B97F4A7C15ULL;
    h = (h ^ coordinate_bits(p.y())) * 0xC2B2AE3D27D4EB4FULL;
    h = (h ^ coordinate_bits(p.z())) * 0x165667B19E3779F9ULL;
    for (std::size_t slot = (h ^ (h >> 29)) & (capacity - 1);; slot = (slot + 1) & (capacity - 1)) {
      if (slots[slot] < 0) {
        slots[slot] = static_cast<std::int32_t>(i);
        break;
      }
      if (positions.col(slots[slot]) == p) return true;
    }
  }
  return false;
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
  if (positions.cols() <= std::numeric_limits<std::int32_t>::max() &&
      !any_duplicate_position(positions)) {
    return;
  }
  // The lexicographically first duplicated position, for a message that names it.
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

Eigen::Matrix3Xd normalized_normals(Eigen::Matrix3Xd normals, const std::string& what) {
  for (Eigen::Index i = 0; i < normals.cols(); ++i) {
    auto n = normals.col(i);
    if (!n.allFinite()) {
      fail(what, "normal of point " + std::to_string(i) + " is not finite " +
                     describe_column(normals, i));
    }
    const double norm = n.norm();
    if (norm < 1e-12) fail(what, "normal of point " + std::to_string(i) + " is zero");
    // Normals that are unit already are kept bit for bit, so a point set sent over the wire or
    // through a file evaluates exactly as the one it came from.
    if (std::abs(norm - 1.0) > 1e-12) n /= norm;
  }
  return normals;
}

void check_size_options(double scale, double fit_size) {
  if (fit_size > 0.0 && scale != 1.0) {
    throw std::invalid_argument("fit_size: set with scale " + shortest_text(scale) +
                                "; give one of them");
  }
}

double size_factor(const Eigen::Matrix3Xd& positions, double scale, double fit_size) {
  check_size_options(scale, fit_size);
  if (!(fit_size > 0.0)) return scale;
  const double diagonal =
      positions.cols() == 0
          ? 0.0
          : (positions.rowwise().maxCoeff() - positions.rowwise().minCoeff()).norm();
  if (!(diagonal > 0.0)) {
    throw std::invalid_argument("fit_size: the object's points all coincide; it has no size");
  }
  return fit_size / diagonal;
}

}  // namespace graspga
