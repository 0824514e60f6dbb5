#pragma once
/// @file
/// Hard point contacts with Coulomb friction, linearized as pyramids, and the 6D wrenches
/// they can exert. The conventions here are the project's contract (docs/contact-model.md):
/// other tools and every test rely on them to the last digit.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/geometry/point_set.h"
#include "core/quality/grasp.h"

namespace graspga {

/// Which Ferrari-Canny wrench set epsilon is measured on.
enum class QualityMetric {
  kL1,    ///< Hull of the union of all contacts' edge wrenches (sum of normal forces <= 1).
  kLinf,  ///< Hull of the Minkowski sum over contacts of {0, edge wrenches} (each normal force
          ///< <= 1), (m+1)^D points for D contacts, as GraspIt.
};

/// Names of the metrics, in enumerator order.
inline constexpr std::array<std::string_view, 2> kQualityMetricNames = {"L1", "Linf"};

/// "L1" / "Linf".
std::string to_string(QualityMetric metric);
/// Parses "l1"/"L1" and "linf"/"Linf". @throws std::invalid_argument naming the value.
QualityMetric parse_quality_metric(const std::string& text);

/// Friction and its linearization, fixed for a whole request.
struct ContactModel {
  double friction_half_angle_deg = 10.0;  ///< Half-angle of the friction cone; mu = tan of it.
  int cone_edges = 8;                     ///< Pyramid edges m per contact (the paper's is 4).
  QualityMetric metric = QualityMetric::kL1;

  /// Coulomb coefficient mu = tan(half-angle).
  double friction_coefficient() const;
};

/// @throws std::invalid_argument if the half-angle is not finite or outside [0, 90) degrees, or
///         cone_edges < 3 (or > 64, beyond which the pyramid is a cone to 0.1%).
void validate_contact_model(const ContactModel& model);

/// Reference frame of the torques: the centroid c of the whole point set and the torque scale
/// rho = max |p - c|, so epsilon is invariant under translation and uniform scaling.
struct WrenchFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double torque_scale = 1.0;
};

/// The frame of a point set. @throws std::invalid_argument if all points coincide (rho = 0).
WrenchFrame make_wrench_frame(const Eigen::Matrix3Xd& positions);

/// Unit tangents (t1, t2) of a unit normal n: t1 = normalize(n x a) with a = e_x if |n_x| < 0.9
/// else e_y, t2 = n x t1.
void contact_tangents(const Eigen::Vector3d& normal, Eigen::Vector3d& t1, Eigen::Vector3d& t2);

/// Edge forces of the friction pyramid, normal component 1:
/// column j is n + mu (cos(2 pi j / m) t1 + sin(2 pi j / m) t2).
/// @param[in]  normal  unit inward normal.
/// @param[out] edges   3 x m, resized.
void friction_cone_edges(const Eigen::Vector3d& normal, double mu, int m, Eigen::Matrix3Xd& edges);

/// Edge wrenches w = (f, (p - c) x f / rho) of one contact.
/// @param[out] wrenches  6 x m block to fill (must already have m columns).
void contact_wrenches(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                      const WrenchFrame& frame, const ContactModel& model,
                      Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> wrenches);

/// The 6 x Dm primitive wrenches of a D-finger grasp, contact i in columns [i m, (i + 1) m).
/// @throws std::out_of_range if an index is outside the point set.
Eigen::Matrix<double, 6, Eigen::Dynamic> grasp_wrenches(const PointSet& points,
                                                        const WrenchFrame& frame,
                                                        const ContactModel& model,
                                                        const Grasp& grasp);

/// The 6 x (m+1)^D points of the L-infinity wrench set: every sum over the D contacts of one of
/// {0, w_i1, ..., w_im}. @param[in] primitive  6 x Dm, as from grasp_wrenches().
Eigen::Matrix<double, 6, Eigen::Dynamic> minkowski_wrenches(
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& primitive, int m);

/// True if two of the grasp's indices are equal (such a chromosome is not a D-finger grasp).
inline bool has_repeated_index(const Grasp& grasp) { return grasp.repeats_an_index(); }

}  // namespace graspga
