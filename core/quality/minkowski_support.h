#pragma once
/// @file
/// Support function of the L-infinity wrench set of a grasp, the Minkowski sum over its contacts
/// of conv{0, w_c1, ..., w_cm}, without forming its (m+1)^D points: the support of a sum is the
/// sum of the supports, and each contact's is max(0, max_j u . w_cj).

#include <Eigen/Core>

#include "core/quality/contact_model.h"
#include "core/quality/expanding_polytope.h"

namespace graspga {

/// The L-infinity wrench set of D contacts with m edges each. A point's id encodes its choice
/// per contact (0 for the zero wrench, j + 1 for edge j) as sum_c choice_c (m + 1)^(3 - c): its
/// column in minkowski_wrenches().
class MinkowskiSupport final : public SupportFunction {
 public:
  /// @param primitive  6 x 4m primitive wrenches, contact c in columns [c m, (c + 1) m), as
  ///                   from grasp_wrenches(); must outlive this object.
  MinkowskiSupport(const Eigen::Ref<const Wrenches>& primitive, int m)
      : primitive_(primitive), m_(m) {}

  double support(const Wrench& direction, Wrench& point, std::int64_t& id) const override;

  /// Id of primitive column `column` (edge column % m of contact column / m, others at zero).
  std::int64_t id_of_primitive(int column) const;

 private:
  Eigen::Ref<const Wrenches> primitive_;
  int m_;
};

}  // namespace graspga
