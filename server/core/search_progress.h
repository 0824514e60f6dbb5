#pragma once
/// @file
/// Bookkeeping shared by the searches: counts evaluations, fills the archive, tracks the best
/// grasp, writes one GenerationReport per generation and asks the callback whether to go on.
/// Internal to graspga_core.

#include <vector>

#include "core/search.h"

namespace graspga {

class SearchProgress {
 public:
  SearchProgress(GraspEvaluator& evaluator, const GenerationCallback& on_generation)
      : evaluator_(evaluator), on_generation_(on_generation) {}

  /// Fitness of one chromosome: epsilon, or 0 for a repeated index (not evaluated by the hull
  /// but counted, as the paper counts population x generations).
  double evaluate(const Grasp& grasp);

  /// Closes a generation of `members` with their `fitness`; returns false if the callback asked
  /// to stop.
  bool finish_generation(int generation, const std::vector<Grasp>& members,
                         const std::vector<double>& fitness);

  /// The result, with the distinct force-closure grasps among the last generation's members.
  SearchResult finish(const std::vector<Grasp>& last_members, const std::vector<double>& fitness,
                      bool stopped);

 private:
  GraspEvaluator& evaluator_;
  const GenerationCallback& on_generation_;
  SearchResult result_;
  double best_epsilon_ = 0.0;
  Grasp best_grasp_{};
};

/// @throws std::invalid_argument for invalid parameters or too few points.
void validate_search_inputs(Eigen::Index num_points, const SearchParameters& parameters);

}  // namespace graspga
