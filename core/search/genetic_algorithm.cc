#include "core/search/genetic_algorithm.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/search/search_progress.h"

namespace graspga {

std::vector<double> linear_scaling(const std::vector<double>& scores, double multiplier) {
  const auto [min_it, max_it] = std::minmax_element(scores.begin(), scores.end());
  const double umin = *min_it;
  const double umax = *max_it;
  if (umax == umin) return scores;
  const double uavg =
      std::accumulate(scores.begin(), scores.end(), 0.0) / static_cast<double>(scores.size());
  const double c = multiplier;
  double a = 0.0;
  double b = 0.0;
  if (umin > (c * uavg - umax) / (c - 1.0)) {  // the best can be c times the average
    const double delta = umax - uavg;
    a = (c - 1.0) * uavg / delta;
    b = uavg * (umax - c * uavg) / delta;
  } else {  // scale as much as possible: the worst maps to 0
    const double delta = uavg - umin;
    a = uavg / delta;
    b = -umin * uavg / delta;
  }
  std::vector<double> scaled(scores.size());
  for (std::size_t i = 0; i < scores.size(); ++i) scaled[i] = std::max(0.0, a * scores[i] + b);
  return scaled;
}

ParentSelector::ParentSelector(const std::vector<double>& scaled_fitness, SelectionScheme scheme)
    : fitness_(scaled_fitness), scheme_(scheme) {
  const std::size_t n = fitness_.size();
  if (scheme_ == SelectionScheme::kPaper) {
    const double best = *std::max_element(fitness_.begin(), fitness_.end());
    for (std::size_t i = 0; i < n; ++i)
      if (fitness_[i] == best) best_.push_back(i);
  } else if (scheme_ == SelectionScheme::kRankProportional) {
    by_rank_.resize(n);
    std::iota(by_rank_.begin(), by_rank_.end(), std::size_t{0});
    std::stable_sort(by_rank_.begin(), by_rank_.end(),
                     [&](std::size_t a, std::size_t b) { return fitness_[a] < fitness_[b]; });
  }
}

std::size_t ParentSelector::select(Random& rng) const {
  switch (scheme_) {
    case SelectionScheme::kPaper:
      return best_[rng.uniform_index(best_.size())];
    case SelectionScheme::kRankProportional: {
      // Rank r (1 = worst) owns the r integers [r(r-1)/2, r(r+1)/2) of [0, n(n+1)/2).
      const std::size_t n = by_rank_.size();
      const std::size_t ticket = rng.uniform_index(n * (n + 1) / 2);
      auto rank = static_cast<std::size_t>(
          (std::sqrt(8.0 * static_cast<double>(ticket) + 1.0) - 1.0) / 2.0);
      while (rank * (rank + 1) / 2 > ticket) --rank;
      while ((rank + 1) * (rank + 2) / 2 <= ticket) ++rank;
      return by_rank_[rank];
    }
    case SelectionScheme::kTournament: {
      const std::size_t a = rng.uniform_index(fitness_.size());
      const std::size_t b = rng.uniform_index(fitness_.size());
      return fitness_[b] > fitness_[a] ? b : a;
    }
  }
  return 0;
}

void one_point_crossover(const Grasp& mom, const Grasp& dad, Grasp& sis, Grasp& bro, Random& rng) {
  const int fingers = mom.fingers();
  sis = Grasp::zeros(fingers);
  bro = Grasp::zeros(fingers);
  const auto cut = static_cast<std::size_t>(rng.uniform_int(0, fingers));
  for (std::size_t i = 0; i < static_cast<std::size_t>(fingers); ++i) {
    sis[i] = i < cut ? mom[i] : dad[i];
    bro[i] = i < cut ? dad[i] : mom[i];
  }
}

int flip_mutation(Grasp& genome, double pmut, Eigen::Index num_points, Random& rng,
                  MutationScheme scheme) {
  if (pmut <= 0.0) return 0;
  const auto n = static_cast<std::size_t>(num_points);
  const int fingers = genome.fingers();
  const double expected = pmut * fingers;
  if (expected < 1.0 || scheme == MutationScheme::kPerGene) {
    int flips = 0;
    for (int i = fingers - 1; i >= 0; --i) {  // GAlib walks the genes from the last
      if (rng.flip(pmut)) {
        genome[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(rng.uniform_index(n));
        ++flips;
      }
    }
    return flips;
  }
  const int flips = static_cast<int>(std::ceil(expected));
  for (int k = 0; k < flips; ++k) {
    const std::size_t position = rng.uniform_index(static_cast<std::size_t>(fingers));
    genome[position] = static_cast<std::int32_t>(rng.uniform_index(n));
  }
  return flips;
}

Grasp random_chromosome(int fingers, Eigen::Index num_points, Random& rng) {
  Grasp grasp = Grasp::zeros(fingers);
  for (auto& gene : grasp)
    gene = static_cast<std::int32_t>(rng.uniform_index(static_cast<std::size_t>(num_points)));
  return grasp;
}

SearchResult run_genetic_algorithm(GraspEvaluator& evaluator, Eigen::Index num_points,
                                   const SearchParameters& parameters, Random& rng,
                                   const GenerationCallback& on_generation) {
  validate_search_inputs(num_points, parameters);
  const auto size = static_cast<std::size_t>(parameters.population);
  SearchProgress progress(evaluator, on_generation, resolve_threads(parameters.threads),
                          parameters.evaluation_budget());

  std::vector<Grasp> population(size);
  std::vector<double> score(size);
  for (std::size_t i = 0; i < size; ++i) {
    population[i] = random_chromosome(parameters.fingers, num_points, rng);
  }
  progress.evaluate(population, score);
  bool go_on = progress.finish_generation(0, population, score);

  std::vector<Grasp> offspring(size);
  std::vector<double> offspring_score(size);
  int generation = 1;
  for (; go_on && generation <= parameters.generations; ++generation) {
    const std::vector<double> scaled = linear_scaling(score, parameters.linear_scaling_multiplier);
    const ParentSelector selector(scaled, parameters.selection);

    std::size_t i = 0;
    for (; i + 1 < size; i += 2) {
      const Grasp& mom = population[selector.select(rng)];
      const Grasp& dad = population[selector.select(rng)];
      if (rng.flip(parameters.crossover_probability)) {
        one_point_crossover(mom, dad, offspring[i], offspring[i + 1], rng);
      } else {
        offspring[i] = mom;
        offspring[i + 1] = dad;
      }
      flip_mutation(offspring[i], parameters.mutation_probability, num_points, rng,
                    parameters.mutation);
      flip_mutation(offspring[i + 1], parameters.mutation_probability, num_points, rng,
                    parameters.mutation);
    }
    if (i < size) {  // odd population: one child from the last pair
      const Grasp& mom = population[selector.select(rng)];
      const Grasp& dad = population[selector.select(rng)];
      if (rng.flip(parameters.crossover_probability)) {
        Grasp unused = Grasp::zeros(parameters.fingers);
        one_point_crossover(mom, dad, offspring[i], unused, rng);
      } else {
        offspring[i] = rng.flip(0.5) ? mom : dad;
      }
      flip_mutation(offspring[i], parameters.mutation_probability, num_points, rng,
                    parameters.mutation);
    }
    progress.evaluate(offspring, offspring_score);

    if (parameters.elitism) {
      const auto old_best = std::max_element(score.begin(), score.end()) - score.begin();
      const auto new_best = std::max_element(offspring_score.begin(), offspring_score.end());
      if (score[static_cast<std::size_t>(old_best)] > *new_best) {
        const auto worst = std::min_element(offspring_score.begin(), offspring_score.end()) -
                           offspring_score.begin();
        offspring[static_cast<std::size_t>(worst)] = population[static_cast<std::size_t>(old_best)];
        offspring_score[static_cast<std::size_t>(worst)] =
            score[static_cast<std::size_t>(old_best)];
      }
    }
    population.swap(offspring);
    score.swap(offspring_score);
    go_on = progress.finish_generation(generation, population, score);
  }
  const bool stopped = generation <= parameters.generations;
  return progress.finish(population, score, stopped);
}

}  // namespace graspga
