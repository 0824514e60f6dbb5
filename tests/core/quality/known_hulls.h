#pragma once
// Wrench sets whose hull distance from the origin is known exactly, for the evaluator tests.

#include <Eigen/Core>

#include "core/common/random.h"

namespace graspga::testing {

/// conv{+-e_i} in 6D, 6 x 12: every facet is at 1/sqrt(6) from the origin.
inline Eigen::Matrix<double, 6, Eigen::Dynamic> cross_polytope() {
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, 12);
  w.leftCols(6) = Eigen::Matrix<double, 6, 6>::Identity();
  w.rightCols(6) = -Eigen::Matrix<double, 6, 6>::Identity();
  return w;
}

/// Every coefficient of `matrix` uniform in [-1, 1], drawn from `rng` in storage order.
template <typename Matrix>
void fill_uniform(Matrix& matrix, Random& rng) {
  for (Eigen::Index i = 0; i < matrix.size(); ++i) matrix.data()[i] = 2.0 * rng.uniform01() - 1.0;
}

}  // namespace graspga::testing
