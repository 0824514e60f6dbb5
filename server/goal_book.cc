#include "server/goal_book.h"

#include <algorithm>
#include <set>

namespace graspga::dds {

void GoalBook::add(GoalPtr goal) {
  queue_.push_back(goal);
  goals_[goal->id] = std::move(goal);
}

GoalBook::GoalPtr GoalBook::find(const Uuid& id) const {
  const auto found = goals_.find(id);
  return found == goals_.end() ? nullptr : found->second;
}

GoalBook::GoalPtr GoalBook::next_queued() {
  if (queue_.empty()) return nullptr;
  GoalPtr goal = queue_.front();
  queue_.pop_front();
  return goal;
}

bool GoalBook::unqueue(const GoalPtr& goal) {
  const auto found = std::find(queue_.begin(), queue_.end(), goal);
  if (found == queue_.end()) return false;
  queue_.erase(found);
  return true;
}

bool GoalBook::queued(const GoalPtr& goal) const {
  return std::find(queue_.begin(), queue_.end(), goal) != queue_.end();
}

void GoalBook::erase(const Uuid& id) {
  const auto found = goals_.find(id);
  if (found == goals_.end()) return;
  unqueue(found->second);
  goals_.erase(found);
}

std::vector<std::pair<Uuid, bool>> GoalBook::expired(BookClock::time_point now,
                                                     std::chrono::duration<double> expiry,
                                                     std::size_t max_results) const {
  std::vector<std::pair<BookClock::time_point, Uuid>> finished;
  if (goals_.size() > max_results) {
    for (const auto& [id, goal] : goals_)
      if (goal->terminal && !goal->result_held) finished.emplace_back(goal->finished, id);
  }
  std::set<Uuid> over_count;
  if (finished.size() > max_results) {
    const std::size_t excess = finished.size() - max_results;
    std::nth_element(finished.begin(), finished.begin() + static_cast<std::ptrdiff_t>(excess - 1),
                     finished.end());
    for (std::size_t k = 0; k < excess; ++k) over_count.insert(finished[k].second);
  }
  std::vector<std::pair<Uuid, bool>> due;
  for (const auto& [id, goal] : goals_) {
    if (!goal->terminal || goal->result_held) continue;
    const bool old = now - goal->finished >= expiry;
    if (old || over_count.count(id)) due.emplace_back(id, old);
  }
  return due;
}

}  // namespace graspga::dds
