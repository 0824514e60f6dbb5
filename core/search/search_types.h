#pragma once
/// @file
/// The vocabulary of the grasp searches (genetic algorithm, random search and the "explore"
/// and "climb" neighbourhood searches): methods and schemes, parameters, progress reports and
/// results. search.h dispatches on the method; the searches themselves include only this header.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/enum_names.h"
#include "core/common/random.h"
#include "core/quality/grasp_evaluator.h"
#include "core/search/archive.h"

namespace graspga {

enum class SearchMethod {
  kGeneticAlgorithm,  ///< The paper's simple GA ("ga").
  kRandomSearch,      ///< Random grasps with the same evaluation budget ("random").
  kExplore,           ///< Archive-driven neighbourhood search for many distinct force-closure
                      ///< grasps at the same budget ("explore", explore_search.h).
  kClimb,             ///< Hill climbing over neighbouring points with restarts, for the best
                      ///< grasp at the same budget ("climb", climb_search.h).
};

/// How the GA picks parents.
enum class SelectionScheme {
  kPaper,             ///< GAlib's GARankSelector: always one of the individuals with the best
                      ///< scaled fitness, uniformly among ties ("paper").
  kRankProportional,  ///< Probability proportional to rank, worst rank 1 ("rank").
  kTournament,        ///< Binary tournament: the better of two uniform picks ("tournament").
};

/// How the GA mutates a child.
enum class MutationScheme {
  kGAlib,    ///< GAlib's allele flip mutator: ceil(pmut * D) uniform positions (with
             ///< replacement) of the D genes get new indices when pmut * D >= 1, else per gene
             ///< ("galib").
  kPerGene,  ///< The textbook reading: each gene independently with probability pmut ("gene").
};

/// Names of the methods, of the selection and of the mutation schemes, in enumerator order.
inline constexpr std::array<std::string_view, 4> kSearchMethodNames = {"ga", "random", "explore",
                                                                       "climb"};
inline constexpr std::array<std::string_view, 3> kSelectionSchemeNames = {"paper", "rank",
                                                                          "tournament"};
inline constexpr std::array<std::string_view, 2> kMutationSchemeNames = {"galib", "gene"};

std::string to_string(SearchMethod method);
std::string to_string(SelectionScheme scheme);
std::string to_string(MutationScheme scheme);
/// @throws std::invalid_argument naming the value and the accepted ones.
SearchMethod parse_search_method(const std::string& text);
/// @throws std::invalid_argument naming the value and the accepted ones.
SelectionScheme parse_selection_scheme(const std::string& text);
/// @throws std::invalid_argument naming the value and the accepted ones.
MutationScheme parse_mutation_scheme(const std::string& text);

/// Everything a search is asked to do. Defaults are the paper's.
struct SearchParameters {
  SearchMethod method = SearchMethod::kGeneticAlgorithm;
  std::uint64_t seed = 1;  ///< Recorded with the run; the search draws from the Random it is given.
  int population = 100;
  int generations = 100;
  double crossover_probability = 0.9;
  double mutation_probability = 0.48;
  SelectionScheme selection = SelectionScheme::kPaper;
  MutationScheme mutation = MutationScheme::kGAlib;
  double linear_scaling_multiplier = 1.2;  ///< GAlib's GALinearScaling default.
  bool elitism = true;
  /// Threads evaluating each generation (0: every core). Does not change the results.
  int threads = 1;
  /// Fingers of every grasp: genes per chromosome (kMinFingers to kMaxFingers; the paper's 4).
  int fingers = kDefaultFingers;

  /// Evaluation budget: population x (generations + 1), initial population included.
  std::int64_t evaluation_budget() const {
    return static_cast<std::int64_t>(population) * (static_cast<std::int64_t>(generations) + 1);
  }
};

/// @throws std::invalid_argument for population < 2, generations < 1, fingers outside [3, 5],
///         probabilities outside [0, 1] or not finite, or a scaling multiplier not > 1.
void validate_search_parameters(const SearchParameters& parameters);

/// Progress after one generation (generation 0 is the initial population). For random search a
/// "generation" is each block of `population` evaluations.
struct GenerationReport {
  int generation = 0;
  std::int64_t evaluations = 0;          ///< Evaluations so far.
  double best_epsilon = 0.0;             ///< Best epsilon found so far (0: no force closure yet).
  double mean_fitness = 0.0;             ///< Mean fitness of this generation's individuals.
  std::size_t unique_force_closure = 0;  ///< Archive size so far.
  Grasp best_grasp{};                    ///< Grasp of best_epsilon (this generation's best while
                                         ///< none is force closure).
};

/// Called after every generation; return false to stop the search after this generation.
using GenerationCallback = std::function<bool(const GenerationReport&)>;

/// Everything a finished (or stopped) search found.
struct SearchResult {
  std::vector<GenerationReport> generations;  ///< One per generation run, in order.
  ForceClosureArchive archive;                ///< Every distinct force-closure grasp.
  std::int64_t evaluations = 0;               ///< Fitness evaluations as the paper counts them.
  std::int64_t distinct_evaluations = 0;      ///< Of those, grasps actually computed (the rest were
                                              ///< repeated indices or grasps seen before).
  std::size_t final_population_force_closure = 0;  ///< Distinct force-closure grasps in the last
                                                   ///< population (GA) or last block (random).
  bool stopped = false;  ///< The callback asked to stop before the last generation.
};

}  // namespace graspga
