#include "core/search/climb_search.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/geometry/point_neighbours.h"
#include "core/search/archive.h"
#include "core/search/local_optima.h"
#include "core/search/random_search.h"
#include "core/search/search_progress.h"

namespace graspga {

namespace {

/// One contact moved to its rank-th nearest neighbour.
struct Move {
  int finger = 0;
  int rank = 0;
};

/// One climb: a force-closure grasp and the single-contact moves of it not tried yet.
struct Walker {
  bool active = false;
  Grasp grasp{};
  double epsilon = 0.0;
  std::vector<Move> moves;  // in a seeded random order
  std::size_t next_move = 0;
  std::optional<Grasp> kicked_from;  // the optimum it was kicked from; none for a uniform start
  // This generation's best move (tried now, or remembered from before).
  Grasp best_move{};
  double best_move_epsilon = 0.0;
};

/// Where a candidate in the block came from: a walker, or none for a uniform grasp.
constexpr int kUniform = -1;

class ClimbSearch {
 public:
  ClimbSearch(GraspEvaluator& evaluator, const Eigen::Matrix3Xd& positions,
              const SearchParameters& parameters, Random& rng,
              const GenerationCallback& on_generation)
      : parameters_(parameters),
        rng_(rng),
        num_points_(positions.cols()),
        neighbours_(positions, std::max(kClimbNeighbours, kClimbKickNeighbours)),
        progress_(evaluator, on_generation, resolve_threads(parameters.threads),
                  parameters.evaluation_budget()),
        size_(static_cast<std::size_t>(parameters.population)),
        walkers_(static_cast<std::size_t>(kClimbWalkers)) {
    // At least kClimbUniformShare of each generation is uniform; the walkers share the rest.
    const auto uniform =
        static_cast<std::size_t>(std::ceil(kClimbUniformShare * static_cast<double>(size_)));
    moves_per_walker_ =
        std::max<std::size_t>(1, (size_ - std::min(uniform, size_)) / walkers_.size());
  }

  SearchResult run() {
    std::vector<Grasp> block;
    std::vector<int> owner;
    std::vector<double> fitness;
    bool go_on = true;
    int generation = 0;
    for (; go_on && generation <= parameters_.generations; ++generation) {
      fill_block(block, owner);
      progress_.evaluate(block, fitness);
      learn(block, owner, fitness);
      go_on = progress_.finish_generation(generation, block, fitness);
    }
    return progress_.finish(block, fitness, generation <= parameters_.generations);
  }

 private:
  void fill_block(std::vector<Grasp>& block, std::vector<int>& owner) {
    block.clear();
    owner.clear();
    this_generation_.clear();
    for (std::size_t w = 0; w < walkers_.size(); ++w) {
      Walker& walker = walkers_[w];
      if (!walker.active) continue;
      walker.best_move_epsilon = 0.0;
      std::size_t tried = 0;
      while (tried < moves_per_walker_ && block.size() < size_ &&
             walker.next_move < walker.moves.size()) {
        const Move& step = walker.moves[walker.next_move++];
        Grasp move = walker.grasp;
        move[static_cast<std::size_t>(step.finger)] =
            neighbours_.neighbour(move[static_cast<std::size_t>(step.finger)], step.rank);
        if (move.repeats_an_index()) continue;
        const Grasp key = ForceClosureArchive::canonical(move);
        if (const auto known = progress_.cached(key)) {  // free: remembered
          consider(walker, move, *known);
          continue;
        }
        if (!this_generation_.insert(key).second) continue;
        block.push_back(move);
        owner.push_back(static_cast<int>(w));
        ++tried;
      }
    }
    while (block.size() < size_) {
      Grasp grasp = random_distinct_grasp(parameters_.fingers, num_points_, rng_);
      for (int attempt = 0; attempt < 16; ++attempt) {  // a new one, unless the set is tiny
        const Grasp key = ForceClosureArchive::canonical(grasp);
        if (!progress_.seen(key) && this_generation_.insert(key).second) break;
        grasp = random_distinct_grasp(parameters_.fingers, num_points_, rng_);
      }
      block.push_back(grasp);
      owner.push_back(kUniform);
    }
  }

  static void consider(Walker& walker, const Grasp& move, double epsilon) {
    if (epsilon > walker.best_move_epsilon) {
      walker.best_move = move;
      walker.best_move_epsilon = epsilon;
    }
  }

  void learn(const std::vector<Grasp>& block, const std::vector<int>& owner,
             const std::vector<double>& fitness) {
    for (std::size_t i = 0; i < block.size(); ++i) {
      if (fitness[i] <= 0.0) continue;
      if (owner[i] == kUniform) {
        starts_.push_back({ForceClosureArchive::canonical(block[i]), fitness[i]});
      } else {
        consider(walkers_[static_cast<std::size_t>(owner[i])], block[i], fitness[i]);
      }
    }
    for (Walker& walker : walkers_) {
      if (walker.active && walker.best_move_epsilon > walker.epsilon) {
        settle(walker, walker.best_move, walker.best_move_epsilon);
      } else if (!walker.active || walker.next_move >= walker.moves.size()) {
        restart(walker);
      }
    }
  }

  /// The walker stands on `grasp` now, with all of its moves untried.
  void settle(Walker& walker, const Grasp& grasp, double epsilon) {
    walker.active = true;
    walker.grasp = grasp;
    walker.epsilon = epsilon;
    walker.moves.clear();
    for (int finger = 0; finger < parameters_.fingers; ++finger)
      for (int rank = 0; rank < std::min(kClimbNeighbours, neighbours_.k()); ++rank)
        walker.moves.push_back({finger, rank});
    std::shuffle(walker.moves.begin(), walker.moves.end(), rng_.engine());
    walker.next_move = 0;
  }

  /// A walker on a local optimum (or idle) starts again: a kick of an elite optimum, or the best
  /// uniform force-closure grasp not climbed from yet; it stays idle when there is neither.
  void restart(Walker& walker) {
    if (walker.active && walker.epsilon > 0.0) {
      const ArchivedGrasp optimum{ForceClosureArchive::canonical(walker.grasp), walker.epsilon};
      optima_.add(optimum, walker.kicked_from ? &*walker.kicked_from : nullptr);
    }
    walker.active = false;
    walker.kicked_from.reset();
    const auto& elite = optima_.elite();
    if (!elite.empty() && rng_.flip(kClimbKickShare)) {
      const Grasp& from = elite[rng_.uniform_index(elite.size())].indices;
      // The kick's own epsilon is unknown: it becomes the walker's grasp at epsilon 0, so the
      // first move that is force closure is taken, and the climb goes on from there.
      settle(walker, kick(from), 0.0);
      walker.kicked_from = from;
      return;
    }
    if (starts_.empty()) return;
    const auto best = std::max_element(
        starts_.begin(), starts_.end(),
        [](const ArchivedGrasp& a, const ArchivedGrasp& b) { return a.epsilon < b.epsilon; });
    settle(walker, best->indices, best->epsilon);
    *best = starts_.back();
    starts_.pop_back();
  }

  /// `grasp` with two contacts moved, each to one of its kClimbKickNeighbours nearest points.
  Grasp kick(Grasp grasp) {
    const auto reach = static_cast<std::size_t>(std::min(kClimbKickNeighbours, neighbours_.k()));
    for (int moved = 0; moved < 2; ++moved) {
      const std::size_t finger = rng_.uniform_index(grasp.size());
      for (int attempt = 0; attempt < 8; ++attempt) {
        const auto to =
            neighbours_.neighbour(grasp[finger], static_cast<int>(rng_.uniform_index(reach)));
        if (std::find(grasp.begin(), grasp.end(), to) == grasp.end()) {
          grasp[finger] = to;
          break;
        }
      }
    }
    return grasp;
  }

  const SearchParameters& parameters_;
  Random& rng_;
  Eigen::Index num_points_;
  NeighbourTable neighbours_;
  SearchProgress progress_;
  std::size_t size_;
  std::size_t moves_per_walker_ = 1;
  std::vector<Walker> walkers_;
  std::vector<ArchivedGrasp> starts_;  // uniform force-closure grasps not climbed from yet
  LocalOptima optima_{kClimbElite, kClimbTabuReturns};
  std::unordered_set<Grasp, GraspHash> this_generation_;
};

}  // namespace

SearchResult run_climb_search(GraspEvaluator& evaluator, const Eigen::Matrix3Xd& positions,
                              const SearchParameters& parameters, Random& rng,
                              const GenerationCallback& on_generation) {
  validate_search_inputs(positions.cols(), parameters);
  ClimbSearch search(evaluator, positions, parameters, rng, on_generation);
  return search.run();
}

}  // namespace graspga
