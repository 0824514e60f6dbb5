#pragma once
// A fast deterministic stand-in for the hull evaluator, for tests of the search logic alone.

#include <algorithm>
#include <memory>

#include "core/quality/grasp_evaluator.h"

namespace graspga::testing {

/// Epsilon of a grasp is a fixed function of its unordered index set: sum/1000 when the sum of
/// the sorted indices is divisible by `modulus`, else 0. Counts its calls.
class FakeEvaluator final : public GraspEvaluator {
 public:
  explicit FakeEvaluator(int modulus = 5) : modulus_(modulus) {}

  double epsilon(const Grasp& grasp) override {
    ++calls;
    if (has_repeated_index(grasp)) return 0.0;
    long sum = 0;
    for (auto i : grasp) sum += i;
    return sum % modulus_ == 0 ? static_cast<double>(sum) / 1000.0 : 0.0;
  }

  std::unique_ptr<GraspEvaluator> clone() const override {
    return std::make_unique<FakeEvaluator>(modulus_);
  }

  long calls = 0;

 private:
  int modulus_;
};

}  // namespace graspga::testing
