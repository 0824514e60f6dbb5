#pragma once
// Wrench sets whose hull distance from the origin is known exactly, for the evaluator tests.

#include <Eigen/Core>

namespace graspga::testing {

/// conv{+-e_i} in 6D, 6 x 12: every facet is at 1/sqrt(6) from the origin.
inline Eigen::Matrix<double, 6, Eigen::Dynamic> cross_polytope() {
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, 12);
  w.leftCols(6) = Eigen::Matrix<double, 6, 6>::Identity();
  w.rightCols(6) = -Eigen::Matrix<double, 6, 6>::Identity();
  return w;
}

}  // namespace graspga::testing
