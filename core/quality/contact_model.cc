#include "core/quality/contact_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "core/common/enum_names.h"

namespace graspga {

std::string to_string(QualityMetric metric) { return enum_name(metric, kQualityMetricNames); }

QualityMetric parse_quality_metric(const std::string& text) {
  return parse_enum<QualityMetric>(text, kQualityMetricNames, "quality metric");
}

double ContactModel::friction_coefficient() const {
  return std::tan(friction_half_angle_deg * M_PI / 180.0);
}

void validate_contact_model(const ContactModel& model) {
  const double angle = model.friction_half_angle_deg;
  if (!std::isfinite(angle) || angle < 0.0 || angle >= 90.0) {
    throw std::invalid_argument("friction half-angle " + std::to_string(angle) +
                                " degrees is outside [0, 90)");
  }
  if (model.cone_edges < 3 || model.cone_edges > 64) {
    throw std::invalid_argument("cone edges " + std::to_string(model.cone_edges) +
                                " is outside [3, 64]");
  }
}

WrenchFrame make_wrench_frame(const Eigen::Matrix3Xd& positions) {
  WrenchFrame frame;
  frame.centroid = positions.rowwise().mean();
  frame.torque_scale = (positions.colwise() - frame.centroid).colwise().norm().maxCoeff();
  if (!(frame.torque_scale > 0.0)) {
    throw std::invalid_argument(
        "all points coincide; the torque scale (largest distance from the "
        "centroid) is zero");
  }
  return frame;
}

void contact_tangents(const Eigen::Vector3d& normal, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const Eigen::Vector3d axis =
      std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  t1 = normal.cross(axis).normalized();
  t2 = normal.cross(t1);
}

namespace {

/// Edge j of m of the friction pyramid at a contact with normal n and tangents t1, t2.
Eigen::Vector3d edge_force(const Eigen::Vector3d& n, const Eigen::Vector3d& t1,
                           const Eigen::Vector3d& t2, double mu, int j, int m) {
  const double angle = 2.0 * M_PI * j / m;
  return n + mu * (std::cos(angle) * t1 + std::sin(angle) * t2);
}

}  // namespace

void friction_cone_edges(const Eigen::Vector3d& normal, double mu, int m, Eigen::Matrix3Xd& edges) {
  Eigen::Vector3d t1, t2;
  contact_tangents(normal, t1, t2);
  edges.resize(3, m);
  for (int j = 0; j < m; ++j) edges.col(j) = edge_force(normal, t1, t2, mu, j, m);
}

void contact_wrenches(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                      const WrenchFrame& frame, const ContactModel& model,
                      Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> wrenches) {
  const int m = model.cone_edges;
  const double mu = model.friction_coefficient();
  Eigen::Vector3d t1, t2;
  contact_tangents(normal, t1, t2);
  const Eigen::Vector3d lever = position - frame.centroid;
  for (int j = 0; j < m; ++j) {
    const Eigen::Vector3d force = edge_force(normal, t1, t2, mu, j, m);
    wrenches.col(j).head<3>() = force;
    wrenches.col(j).tail<3>() = lever.cross(force) / frame.torque_scale;
  }
}

Eigen::Matrix<double, 6, Eigen::Dynamic> grasp_wrenches(const PointSet& points,
                                                        const WrenchFrame& frame,
                                                        const ContactModel& model,
                                                        const Grasp& grasp) {
  const int m = model.cone_edges;
  const int fingers = grasp.fingers();
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches(6, fingers * m);
  for (int i = 0; i < fingers; ++i) {
    const auto index = grasp[static_cast<std::size_t>(i)];
    if (index < 0 || index >= points.size()) {
      throw std::out_of_range("grasp index " + std::to_string(index) + " is outside the " +
                              std::to_string(points.size()) + " points");
    }
    contact_wrenches(points.positions.col(index), points.normals.col(index), frame, model,
                     wrenches.middleCols(i * m, m));
  }
  return wrenches;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> minkowski_wrenches(
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& primitive, int m) {
  const auto contacts = static_cast<int>(primitive.cols() / m);
  const int choices = m + 1;
  Eigen::Index count = 1;
  for (int c = 0; c < contacts; ++c) count *= choices;
  Eigen::Matrix<double, 6, Eigen::Dynamic> sums(6, count);
  // Column k spells its choices in base m + 1, contact 0 the most significant digit; choice 0
  // of a contact is the zero wrench, choice j > 0 its edge j - 1.
  for (Eigen::Index column = 0; column < count; ++column) {
    std::array<int, kMaxFingers> choice{};
    Eigen::Index rest = column;
    for (int c = contacts - 1; c >= 0; --c) {
      choice[static_cast<std::size_t>(c)] = static_cast<int>(rest % choices);
      rest /= choices;
    }
    // Summed from contact 0 on, as the reference always has (the last bits are part of it).
    Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
    for (int c = 0; c < contacts; ++c) {
      const int j = choice[static_cast<std::size_t>(c)];
      if (j > 0) sum += primitive.col(c * m + j - 1);
    }
    sums.col(column) = sum;
  }
  return sums;
}

}  // namespace graspga
