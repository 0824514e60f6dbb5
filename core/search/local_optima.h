#pragma once
/// @file
/// The local optima a climb has found, as the climb's restarts use them: an elite of the best
/// distinct ones to kick from, and a tabu on an optimum whose kicks keep climbing back to
/// optima known already. Kicking only the best grasp stalls a climb for good when the best
/// optimum's kicks all return to it; kicking the elite, and retiring an optimum that leads
/// nowhere new, moves the restarts on.

#include <cstddef>
#include <unordered_set>
#include <vector>

#include "core/search/archive.h"

namespace graspga {

/// Distinct local optima: the best `capacity` of them to kick from, each retired once
/// `tabu_returns` climbs kicked from it have ended at optima found before.
class LocalOptima {
 public:
  /// @throws std::invalid_argument for capacity < 1 or tabu_returns < 1.
  LocalOptima(std::size_t capacity, int tabu_returns);

  /// What a climb kicked from `kicked_from` (or from a uniform grasp: nullptr) ended at:
  /// `optimum` (ascending indices, epsilon > 0). A new optimum enters the elite when it is
  /// among the best; a known one counts as a return against `kicked_from`.
  /// @return true if `optimum` was not found before.
  bool add(const ArchivedGrasp& optimum, const Grasp* kicked_from);

  /// The elite, best first: the optima restarts kick from.
  const std::vector<ArchivedGrasp>& elite() const { return elite_; }

  /// How many distinct optima were found (the retired and those below the elite included).
  std::size_t found() const { return seen_.size(); }

 private:
  std::size_t capacity_;
  int tabu_returns_;
  std::vector<ArchivedGrasp> elite_;  // best first
  std::vector<int> returns_;          // beside elite_
  std::unordered_set<Grasp, GraspHash> seen_;
};

}  // namespace graspga
