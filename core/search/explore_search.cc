#include "core/search/explore_search.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>
#include <vector>

#include "core/geometry/point_neighbours.h"
#include "core/search/archive.h"
#include "core/search/random_search.h"
#include "core/search/search_progress.h"

namespace graspga {

namespace {

/// The parent with one or two contacts moved to nearby points, each the less used of two
/// uniform neighbours (all D stay distinct), or the parent itself when no move keeps them
/// distinct.
Grasp neighbour_of(const Grasp& parent, NeighbourTable& neighbours, const std::vector<int>& usage,
                   Random& rng) {
  Grasp child = parent;
  const int moves = rng.flip(kExploreSecondMove) ? 2 : 1;
  for (int m = 0; m < moves; ++m) {
    const std::size_t finger = rng.uniform_index(parent.size());
    for (int attempt = 0; attempt < 8; ++attempt) {
      const auto k = static_cast<std::size_t>(neighbours.k());
      std::int32_t to = neighbours.neighbour(child[finger], static_cast<int>(rng.uniform_index(k)));
      const std::int32_t other =
          neighbours.neighbour(child[finger], static_cast<int>(rng.uniform_index(k)));
      if (usage[static_cast<std::size_t>(other)] < usage[static_cast<std::size_t>(to)]) to = other;
      if (std::find(child.begin(), child.end(), to) == child.end()) {
        child[finger] = to;
        break;
      }
    }
  }
  return child;
}

/// The best of kExploreTournament uniform picks among the force-closure grasps found, scored
/// epsilon / sqrt(1 + u) with u the found grasps using its contacts: good grasps in
/// little-explored regions win.
const Grasp& pick_parent(const std::vector<ArchivedGrasp>& found, const std::vector<int>& usage,
                         Random& rng) {
  const auto score = [&](const ArchivedGrasp& g) {
    int used = 0;
    for (const auto index : g.indices) used += usage[static_cast<std::size_t>(index)];
    return g.epsilon / std::sqrt(1.0 + used);
  };
  const ArchivedGrasp* parent = &found[rng.uniform_index(found.size())];
  double best = score(*parent);
  for (int pick = 1; pick < kExploreTournament; ++pick) {
    const ArchivedGrasp& other = found[rng.uniform_index(found.size())];
    const double s = score(other);
    if (s > best) {
      parent = &other;
      best = s;
    }
  }
  return parent->indices;
}

}  // namespace

SearchResult run_explore_search(GraspEvaluator& evaluator, const Eigen::Matrix3Xd& positions,
                                const SearchParameters& parameters, Random& rng,
                                const GenerationCallback& on_generation) {
  const Eigen::Index num_points = positions.cols();
  validate_search_inputs(num_points, parameters);
  NeighbourTable neighbours(positions, kExploreNeighbours);
  const auto size = static_cast<std::size_t>(parameters.population);
  SearchProgress progress(evaluator, on_generation, resolve_threads(parameters.threads),
                          parameters.evaluation_budget());

  std::vector<ArchivedGrasp> found;  // force-closure grasps so far, in the order found
  std::vector<int> usage(static_cast<std::size_t>(num_points), 0);  // found grasps per point
  std::vector<Grasp> block(size);
  std::vector<bool> fresh(size);
  std::vector<double> fitness(size);
  std::unordered_set<Grasp, GraspHash> this_generation;
  bool go_on = true;
  int generation = 0;
  for (; go_on && generation <= parameters.generations; ++generation) {
    this_generation.clear();
    for (std::size_t i = 0; i < size; ++i) {
      Grasp candidate{};
      bool is_fresh = false;
      for (int attempt = 0; attempt < kExploreAttempts && !is_fresh; ++attempt) {
        if (found.empty() || rng.flip(kExploreRandomShare)) {
          candidate = random_distinct_grasp(parameters.fingers, num_points, rng);
        } else {
          candidate = neighbour_of(pick_parent(found, usage, rng), neighbours, usage, rng);
        }
        const Grasp key = ForceClosureArchive::canonical(candidate);
        is_fresh = !progress.seen(key) && this_generation.insert(key).second;
      }
      if (!is_fresh)
        candidate = random_distinct_grasp(parameters.fingers, num_points, rng);  // tiny point sets
      block[i] = candidate;
      fresh[i] = is_fresh;
    }
    progress.evaluate(block, fitness);
    for (std::size_t i = 0; i < size; ++i) {
      if (fresh[i] && fitness[i] > 0.0) {
        found.push_back({ForceClosureArchive::canonical(block[i]), fitness[i]});
        for (const auto index : block[i]) ++usage[static_cast<std::size_t>(index)];
      }
    }
    go_on = progress.finish_generation(generation, block, fitness);
  }
  return progress.finish(block, fitness, generation <= parameters.generations);
}

}  // namespace graspga
