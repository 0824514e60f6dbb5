#pragma once
/// @file
/// Bookkeeping shared by the searches: counts evaluations, fills the archive, tracks the best
/// grasp, writes one GenerationReport per generation and asks the callback whether to go on.
/// Internal to graspga_core.

#include <optional>
#include <unordered_map>
#include <vector>

#include "core/common/threads.h"
#include "core/quality/batch_evaluator.h"
#include "core/search/archive.h"
#include "core/search/search.h"

namespace graspga {

class SearchProgress {
 public:
  /// @param budget  the evaluations the search will make: the cache of distinct grasps is sized
  ///                 for that many up front (at most 2^20), so that it never rehashes mid-run.
  SearchProgress(GraspEvaluator& evaluator, const GenerationCallback& on_generation, int threads,
                 std::int64_t budget = 0);

  /// Fitness of each chromosome: epsilon, or 0 for a repeated index. Every member counts as an
  /// evaluation (the paper counts population x generations), but each distinct grasp (as an
  /// unordered index set) is computed once per search, on `threads` threads, always in the
  /// canonical (ascending) order, so results do not depend on the thread count or on the order
  /// in which a chromosome lists its contacts.
  void evaluate(const std::vector<Grasp>& members, std::vector<double>& fitness);

  /// True if this grasp (in canonical order) was evaluated before in this search.
  bool seen(const Grasp& canonical) const { return cache_.count(canonical) != 0; }

  /// The fitness of a grasp (in canonical order) evaluated before in this search, if it was.
  std::optional<double> cached(const Grasp& canonical) const {
    const auto found = cache_.find(canonical);
    if (found == cache_.end()) return std::nullopt;
    return found->second;
  }

  /// Closes a generation of `members` with their `fitness`; returns false if the callback asked
  /// to stop.
  bool finish_generation(int generation, const std::vector<Grasp>& members,
                         const std::vector<double>& fitness);

  /// The result, with the distinct force-closure grasps among the last generation's members.
  SearchResult finish(const std::vector<Grasp>& last_members, const std::vector<double>& fitness,
                      bool stopped);

 private:
  BatchEvaluator batch_;
  const GenerationCallback& on_generation_;
  std::unordered_map<Grasp, double, GraspHash> cache_;
  std::vector<Grasp> misses_;         // scratch, reused every generation
  std::vector<double> miss_epsilon_;  // scratch
  SearchResult result_;
  double best_epsilon_ = 0.0;
  Grasp best_grasp_{};
};

/// @throws std::invalid_argument for invalid parameters or too few points.
void validate_search_inputs(Eigen::Index num_points, const SearchParameters& parameters);

}  // namespace graspga
