#pragma once
/// @file
/// Every distinct force-closure grasp a search has found: the paper's "unique solutions".

#include <cstddef>
#include <unordered_map>
#include <vector>

#include "core/contact_model.h"

namespace graspga {

/// A force-closure grasp and its epsilon.
struct ArchivedGrasp {
  Grasp indices;   ///< Ascending: the grasp as an unordered set of contacts.
  double epsilon;  ///< > 0.
};

/// Hash of a grasp's 4 indices in their given order (callers canonicalize first when the order
/// must not matter).
struct GraspHash {
  std::size_t operator()(const Grasp& grasp) const;
};

/// Distinct force-closure grasps keyed by their unordered index set: {3, 1, 2, 0} and
/// {0, 1, 2, 3} are one grasp. Grasps that are not force closure (epsilon 0) are never stored.
class ForceClosureArchive {
 public:
  /// Records a grasp; returns true if it was force closure and not yet known.
  bool add(const Grasp& grasp, double epsilon);

  /// Number of distinct force-closure grasps.
  std::size_t size() const { return epsilon_by_grasp_.size(); }

  bool contains(const Grasp& grasp) const;

  /// At most k grasps, best epsilon first, ties by ascending indices (deterministic).
  std::vector<ArchivedGrasp> best(std::size_t k) const;

  /// The grasp as stored: its indices in ascending order.
  static Grasp canonical(Grasp grasp);

 private:
  std::unordered_map<Grasp, double, GraspHash> epsilon_by_grasp_;
};

}  // namespace graspga
