#include "core/search/archive.h"

#include <algorithm>

namespace graspga {

bool ForceClosureArchive::add(const Grasp& grasp, double epsilon) {
  if (!(epsilon > 0.0)) return false;
  return epsilon_by_grasp_.emplace(canonical(grasp), epsilon).second;
}

bool ForceClosureArchive::contains(const Grasp& grasp) const {
  return epsilon_by_grasp_.count(canonical(grasp)) != 0;
}

std::vector<ArchivedGrasp> ForceClosureArchive::best(std::size_t k) const {
  std::vector<ArchivedGrasp> all;
  all.reserve(epsilon_by_grasp_.size());
  for (const auto& [indices, epsilon] : epsilon_by_grasp_) all.push_back({indices, epsilon});
  auto better = [](const ArchivedGrasp& a, const ArchivedGrasp& b) {
    if (a.epsilon != b.epsilon) return a.epsilon > b.epsilon;
    return a.indices < b.indices;
  };
  const std::size_t n = std::min(k, all.size());
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end(), better);
  all.resize(n);
  return all;
}

}  // namespace graspga
