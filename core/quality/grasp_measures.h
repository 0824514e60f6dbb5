#pragma once
/// @file
/// Quality measures of a reported grasp beyond its epsilon (docs/search.md, "Quality measures"):
///   - the volume of its grasp wrench space, GraspIt!'s volume quality: the 6D volume of the
///     hull of the primitive wrenches (L1) or of their Minkowski sums (L-infinity);
///   - a robust epsilon under contact-position noise: each of K seeded samples moves every
///     contact to a point of the object drawn uniformly among those within radius r of it (the
///     contact itself included), and the sample's epsilon is that grasp's (0 when it is not
///     force closure or two contacts meet); reported as the mean and the 10th percentile
///     (nearest rank: the ceil(0.1 K)-th smallest) of the K epsilons.
/// Hand and scene constraints are not applied to the moved contacts: the measure asks whether
/// the grasp survives a contact landing off its point, wherever that is.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/random.h"
#include "core/quality/contact_model.h"
#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp.h"
#include "core/quality/grasp_evaluator.h"
#include "core/quality/qhull_quality.h"

namespace graspga {

/// The order of the reported grasps.
enum class GraspSortKey {
  kEpsilon,     ///< Best epsilon first (the default, and the order of the archive).
  kVolume,      ///< Largest wrench-space volume first.
  kRobustMean,  ///< Largest robust mean epsilon first.
  kRobustP10,   ///< Largest robust 10th-percentile epsilon first.
};

/// Names of the sort keys, in enumerator order.
inline constexpr std::array<std::string_view, 4> kGraspSortKeyNames = {"epsilon", "volume",
                                                                       "robust_mean", "robust_p10"};

std::string to_string(GraspSortKey key);
/// @throws std::invalid_argument naming the value and the accepted ones.
GraspSortKey parse_grasp_sort_key(const std::string& text);

/// A measure asked for or not.
enum class Toggle { kOff, kOn };

/// Names of the toggle's values, in enumerator order.
inline constexpr std::array<std::string_view, 2> kToggleNames = {"off", "on"};

/// Which measures a request asks for, and the order of its grasps.
struct MeasureParameters {
  Toggle volume = Toggle::kOff;  ///< The wrench-space volume (always computed to sort by it).
  int robust_samples = 0;        ///< K; 0: no robust epsilon.
  double robust_radius = 0.0;    ///< r, in the object's unit; > 0 when robust_samples > 0.
  GraspSortKey sort_by = GraspSortKey::kEpsilon;

  bool wants_volume() const { return volume == Toggle::kOn || sort_by == GraspSortKey::kVolume; }
  bool wants_robust() const { return robust_samples > 0; }
};

/// Checks the measures asked for D-finger grasps under `model`.
/// @throws std::invalid_argument "FIELD: DETAIL" when a volume is out of reach
///         (volume_out_of_reach()), robust samples are asked without a radius > 0, or a sort by
///         a robust figure without robust samples.
void validate_measure_parameters(const MeasureParameters& parameters, const ContactModel& model,
                                 int fingers);

/// Most points of an L-infinity wrench space whose volume is computed: (m+1)^D, 6561 for the
/// default 8 edges and 4 fingers (seconds a grasp); beyond it a hull is out of reach.
inline constexpr long kMaxVolumePoints = 6561;

/// Empty when the volume of a D-finger grasp's wrench space under `model` can be computed, else
/// why not ("the L-infinity wrench space of 5 contacts with 8 edges has 59049 points, above
/// 6561: its hull is out of reach").
std::string volume_out_of_reach(const ContactModel& model, int fingers);

/// A grasp's measures; each is set when it was asked for.
struct GraspMeasures {
  std::optional<double> volume;
  std::optional<double> robust_mean;
  std::optional<double> robust_p10;
};

/// The 6D volume of the grasp's wrench space under the problem's metric (0 when the wrenches
/// span fewer than 6 dimensions), from a Qhull hull. @throws std::out_of_range for a bad index.
double wrench_space_volume(const GraspProblem& problem, const Grasp& grasp, QhullQuality& hull);

/// Robust epsilon of grasps of one problem: the points within the radius of each point, found
/// once per contact on a uniform grid of cell r.
class RobustEpsilon {
 public:
  /// @param problem  must outlive this object. @throws std::invalid_argument for radius <= 0
  ///                 or not finite.
  RobustEpsilon(const GraspProblem& problem, double radius, EvaluatorKind kind);

  /// The points within the radius of point i (i itself included), ascending.
  const std::vector<std::int32_t>& nearby(std::int32_t i);

  /// The mean and 10th percentile of `samples` epsilons of moved copies of the grasp.
  /// @pre samples >= 1.
  std::pair<double, double> evaluate(const Grasp& grasp, int samples, Random& rng);

 private:
  /// The key of the grid cell of p, moved by (dx, dy, dz) cells.
  std::int64_t cell_key(const Eigen::Vector3d& p, int dx = 0, int dy = 0, int dz = 0) const;

  const GraspProblem& problem_;
  double radius_;
  std::unique_ptr<GraspEvaluator> evaluator_;
  Eigen::Vector3d lo_;
  std::vector<std::pair<std::int64_t, std::int32_t>> cells_;  // (cell key, point), sorted
  std::vector<std::vector<std::int32_t>> nearby_;             // filled on first use
  std::vector<bool> known_;
  std::vector<double> epsilons_;  // scratch
};

/// Asked before each grasp's measure: false stops the measures there (a cancel, a time limit).
using KeepMeasuring = std::function<bool()>;

/// The measures of each grasp, in order; the robust samples draw from Random(seed) in the order
/// of the grasps, so a seed gives the same figures everywhere. When `keep_going` says stop, the
/// grasps not measured yet keep no measure (a volume of L-infinity wrench spaces takes seconds
/// a grasp, so a cancel waits for one grasp's measure at most).
std::vector<GraspMeasures> measure_grasps(const GraspProblem& problem,
                                          const std::vector<Grasp>& grasps,
                                          const MeasureParameters& parameters, EvaluatorKind kind,
                                          std::uint64_t seed, const KeepMeasuring& keep_going = {});

}  // namespace graspga
