#include "core/search/local_optima.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace graspga {

LocalOptima::LocalOptima(std::size_t capacity, int tabu_returns)
    : capacity_(capacity), tabu_returns_(tabu_returns) {
  if (capacity < 1) throw std::invalid_argument("local optima: the elite needs room for one");
  if (tabu_returns < 1)
    throw std::invalid_argument("local optima: tabu_returns must be at least 1");
}

bool LocalOptima::add(const ArchivedGrasp& optimum, const Grasp* kicked_from) {
  const bool is_new = seen_.insert(optimum.indices).second;
  if (!is_new && kicked_from != nullptr) {
    const auto kicked = std::find_if(elite_.begin(), elite_.end(), [&](const ArchivedGrasp& e) {
      return e.indices == *kicked_from;
    });
    if (kicked != elite_.end()) {
      const auto at = std::distance(elite_.begin(), kicked);
      if (++returns_[static_cast<std::size_t>(at)] >= tabu_returns_) {
        elite_.erase(kicked);
        returns_.erase(returns_.begin() + at);
      }
    }
  }
  if (!is_new) return false;
  // Best first; among equals the older first, so the order does not depend on the sort.
  const auto at = std::upper_bound(
      elite_.begin(), elite_.end(), optimum,
      [](const ArchivedGrasp& a, const ArchivedGrasp& b) { return a.epsilon > b.epsilon; });
  const auto index = std::distance(elite_.begin(), at);
  if (static_cast<std::size_t>(index) < capacity_) {
    elite_.insert(at, optimum);
    returns_.insert(returns_.begin() + index, 0);
    if (elite_.size() > capacity_) {
      elite_.pop_back();
      returns_.pop_back();
    }
  }
  return true;
}

}  // namespace graspga
