#pragma once
/// @file
/// Every distinct force-closure grasp a search has found: the paper's "unique solutions".

#include <cstddef>
#include <unordered_map>
#include <vector>

#include "core/quality/contact_model.h"

namespace graspga {

/// A force-closure grasp and its epsilon.
struct ArchivedGrasp {
  Grasp indices;   ///< Ascending: the grasp as an unordered set of contacts.
  double epsilon;  ///< > 0.
};

/// Hash of a grasp's indices in their given order (callers canonicalize first when the order
/// must not matter). Inline: the searches hash several grasps per evaluation.
struct GraspHash {
  std::size_t operator()(const Grasp& grasp) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull ^ grasp.size();
    for (auto index : grasp.slots()) {
      h = (h ^ static_cast<std::uint32_t>(index)) * 0xBF58476D1CE4E5B9ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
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
  static Grasp canonical(const Grasp& grasp) { return grasp.sorted(); }

 private:
  std::unordered_map<Grasp, double, GraspHash> epsilon_by_grasp_;
};

}  // namespace graspga
