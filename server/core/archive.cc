#include "core/archive.h"

#include <algorithm>

namespace graspga {

Grasp ForceClosureArchive::canonical(Grasp grasp) {
  std::sort(grasp.begin(), grasp.end());
  return grasp;
}

std::size_t GraspHash::operator()(const Grasp& grasp) const {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (auto index : grasp) h = (h ^ static_cast<std::uint32_t>(index)) * 0xBF58476D1CE4E5B9ull;
  return static_cast<std::size_t>(h ^ (h >> 31));
}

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
