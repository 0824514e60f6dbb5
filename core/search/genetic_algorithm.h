#pragma once
/// @file
/// The paper's simple genetic algorithm, with GAlib's semantics (GASimpleGA, GARankSelector,
/// GALinearScaling, GA1DArrayGenome::OnePointCrossover, GA1DArrayAlleleGenome::FlipMutator).
/// The operators are exposed one by one so each can be tested against GAlib's definition;
/// docs/search.md describes them.

#include <vector>

#include "core/search/search.h"

namespace graspga {

/// GAlib's GALinearScaling: fitness = a * score + b with Goldberg's prescale for multiplier c
/// (the best becomes c times the average when that keeps the worst >= 0, otherwise the worst
/// maps to 0 and the average stays); equal scores are copied unchanged. Scores must be >= 0.
/// @param[in] scores  raw scores of the population.
std::vector<double> linear_scaling(const std::vector<double>& scores, double multiplier);

/// Picks parents from one generation's scaled fitness.
class ParentSelector {
 public:
  /// Keeps a reference to `scaled_fitness`, which must outlive the selector.
  ParentSelector(const std::vector<double>& scaled_fitness, SelectionScheme scheme);
  /// A temporary would dangle: refused at compile time.
  ParentSelector(std::vector<double>&& scaled_fitness, SelectionScheme scheme) = delete;

  /// Index of the chosen parent.
  std::size_t select(Random& rng) const;

 private:
  const std::vector<double>& fitness_;
  SelectionScheme scheme_;
  std::vector<std::size_t> best_;     // kPaper: individuals tied at the best fitness.
  std::vector<std::size_t> by_rank_;  // kRankProportional: individuals, worst first.
};

/// One-point crossover of GAlib over D genes (D fingers, mom's and dad's alike): a cut uniform
/// in [0, D] (both ends included); sis takes mom's genes before the cut and dad's from it, bro
/// the reverse.
void one_point_crossover(const Grasp& mom, const Grasp& dad, Grasp& sis, Grasp& bro, Random& rng);

/// GAlib's FlipMutator for an allele array of D genes (MutationScheme::kGAlib): when
/// pmut * D >= 1, ceil(pmut * D) times a uniform position (with replacement) gets a uniform index
/// in [0, num_points); otherwise each gene is replaced with probability pmut, as always with
/// MutationScheme::kPerGene. Returns the number of replacements made.
int flip_mutation(Grasp& genome, double pmut, Eigen::Index num_points, Random& rng,
                  MutationScheme scheme = MutationScheme::kGAlib);

/// A uniformly random chromosome of `fingers` genes (indices may repeat, as in GAlib's
/// initializer).
Grasp random_chromosome(int fingers, Eigen::Index num_points, Random& rng);

/// The simple GA: initial random population, then `generations` non-overlapping generations of
/// select / cross over / mutate, with elitism (the old best replaces the new worst when better).
/// Fitness is epsilon (0 when not force closure or an index repeats).
/// @throws std::invalid_argument for invalid parameters or num_points < parameters.fingers.
SearchResult run_genetic_algorithm(GraspEvaluator& evaluator, Eigen::Index num_points,
                                   const SearchParameters& parameters, Random& rng,
                                   const GenerationCallback& on_generation = {});

}  // namespace graspga
