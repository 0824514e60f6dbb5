#include "core/search/hand_constraints.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "core/common/number_text.h"

namespace graspga {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string number(double value) { return shortest_text(value); }

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool in_halfspace(const ExcludedHalfspace& h, const Eigen::Vector3d& p) {
  return h.normal.dot(p) > h.offset;
}

bool in_box(const ExcludedBox& b, const Eigen::Vector3d& p) {
  return (p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all();
}

bool in_cone(const ApproachCone& a, const Eigen::Vector3d& n) {
  // angle(n, d) <= A  <=>  n . d >= |n| |d| cos A.
  const double limit = std::cos(a.max_angle_deg * kPi / 180.0);
  return n.dot(a.direction) >= n.norm() * a.direction.norm() * limit;
}

}  // namespace

void validate_hand_constraints(const HandConstraints& c) {
  auto length = [](double value, const char* name) {
    if (!std::isfinite(value) || value < 0.0) {
      throw std::invalid_argument(std::string(name) + ": " + number(value) +
                                  " is not a finite length >= 0 (0: no limit)");
    }
  };
  length(c.max_span, "max_span");
  length(c.min_separation, "min_separation");
  if (c.max_span > 0.0 && c.min_separation > c.max_span) {
    throw std::invalid_argument("min_separation: " + number(c.min_separation) +
                                " is above max_span " + number(c.max_span) +
                                ": no two contacts could keep both");
  }
  for (std::size_t i = 0; i < c.excluded_halfspaces.size(); ++i) {
    const ExcludedHalfspace& h = c.excluded_halfspaces[i];
    const std::string name = "exclude_halfspace[" + std::to_string(i) + "]";
    if (!finite(h.normal) || !std::isfinite(h.offset)) {
      throw std::invalid_argument(name + ": the normal and offset must be finite");
    }
    if (h.normal.isZero()) throw std::invalid_argument(name + ": the normal is zero");
  }
  for (std::size_t i = 0; i < c.excluded_boxes.size(); ++i) {
    const ExcludedBox& b = c.excluded_boxes[i];
    const std::string name = "exclude_box[" + std::to_string(i) + "]";
    if (!finite(b.min) || !finite(b.max)) {
      throw std::invalid_argument(name + ": the corners must be finite");
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (b.min[axis] > b.max[axis]) {
        throw std::invalid_argument(name + ": " + "xyz"[axis] + "0 = " + number(b.min[axis]) +
                                    " is above " + "xyz"[axis] + "1 = " + number(b.max[axis]));
      }
    }
  }
  if (c.approach) {
    const ApproachCone& a = *c.approach;
    if (!finite(a.direction) || a.direction.isZero()) {
      throw std::invalid_argument("approach: the direction must be finite and not zero");
    }
    if (!std::isfinite(a.max_angle_deg) || !(a.max_angle_deg > 0.0) || a.max_angle_deg > 180.0) {
      throw std::invalid_argument("approach: " + number(a.max_angle_deg) +
                                  " deg is outside (0, 180]");
    }
  }
}

bool point_allowed(const HandConstraints& c, const Eigen::Vector3d& position,
                   const Eigen::Vector3d& normal) {
  for (const auto& h : c.excluded_halfspaces) {
    if (in_halfspace(h, position)) return false;
  }
  for (const auto& b : c.excluded_boxes) {
    if (in_box(b, position)) return false;
  }
  return !c.approach || in_cone(*c.approach, normal);
}

std::vector<std::int32_t> allowed_points(const HandConstraints& c, const PointSet& points) {
  std::vector<std::int32_t> allowed;
  allowed.reserve(static_cast<std::size_t>(points.size()));
  for (Eigen::Index p = 0; p < points.size(); ++p) {
    if (point_allowed(c, points.positions.col(p), points.normals.col(p))) {
      allowed.push_back(static_cast<std::int32_t>(p));
    }
  }
  return allowed;
}

bool pairs_allowed(const HandConstraints& c, const Eigen::Matrix3Xd& positions,
                   const Grasp& grasp) {
  const double max2 = c.max_span * c.max_span;
  const double min2 = c.min_separation * c.min_separation;
  for (std::size_t i = 0; i < grasp.size(); ++i) {
    for (std::size_t j = i + 1; j < grasp.size(); ++j) {
      const double d2 = (positions.col(grasp[i]) - positions.col(grasp[j])).squaredNorm();
      if (c.max_span > 0.0 && d2 > max2) return false;
      if (c.min_separation > 0.0 && d2 < min2) return false;
    }
  }
  return true;
}

std::string constraint_violation(const HandConstraints& c, const PointSet& points,
                                 const Grasp& grasp) {
  for (const auto index : grasp) {
    if (index < 0 || index >= points.size()) {
      return "index " + std::to_string(index) + " is outside the " + std::to_string(points.size()) +
             " points";
    }
    const Eigen::Vector3d p = points.positions.col(index);
    const std::string point = "point " + std::to_string(index);
    for (std::size_t h = 0; h < c.excluded_halfspaces.size(); ++h) {
      if (in_halfspace(c.excluded_halfspaces[h], p)) {
        return point + " is in excluded halfspace " + std::to_string(h);
      }
    }
    for (std::size_t b = 0; b < c.excluded_boxes.size(); ++b) {
      if (in_box(c.excluded_boxes[b], p)) return point + " is in excluded box " + std::to_string(b);
    }
    if (c.approach && !in_cone(*c.approach, points.normals.col(index))) {
      return point + "'s normal is more than " + number(c.approach->max_angle_deg) +
             " deg from the approach direction";
    }
  }
  for (std::size_t i = 0; i < grasp.size(); ++i) {
    for (std::size_t j = i + 1; j < grasp.size(); ++j) {
      const Eigen::Vector3d d = points.positions.col(grasp[i]) - points.positions.col(grasp[j]);
      const double d2 = d.squaredNorm();  // compared as pairs_allowed() does
      const std::string pair = "contacts " + std::to_string(grasp[i]) + " and " +
                               std::to_string(grasp[j]) + " are " + number(d.norm()) + " apart, ";
      if (c.max_span > 0.0 && d2 > c.max_span * c.max_span) {
        return pair + "above max_span " + number(c.max_span);
      }
      if (c.min_separation > 0.0 && d2 < c.min_separation * c.min_separation) {
        return pair + "below min_separation " + number(c.min_separation);
      }
    }
  }
  return {};
}

}  // namespace graspga
