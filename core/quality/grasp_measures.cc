#include "core/quality/grasp_measures.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/common/enum_names.h"
#include "core/quality/contact_model.h"

namespace graspga {

std::string to_string(GraspSortKey key) { return enum_name(key, kGraspSortKeyNames); }

GraspSortKey parse_grasp_sort_key(const std::string& text) {
  return parse_enum<GraspSortKey>(text, kGraspSortKeyNames, "sort key");
}

void validate_measure_parameters(const MeasureParameters& parameters, const ContactModel& model,
                                 int fingers) {
  if (parameters.wants_volume()) {
    const std::string reach = volume_out_of_reach(model, fingers);
    if (!reach.empty()) throw std::invalid_argument("volume_quality: " + reach);
  }
  if (parameters.robust_samples < 0) {
    throw std::invalid_argument("robust_samples: must be at least 0, got " +
                                std::to_string(parameters.robust_samples));
  }
  if (parameters.wants_robust() &&
      !(std::isfinite(parameters.robust_radius) && parameters.robust_radius > 0.0)) {
    throw std::invalid_argument(
        "robust_radius: must be > 0 when robust_samples is set (contacts move to points within "
        "it)");
  }
  if (!parameters.wants_robust() && (parameters.sort_by == GraspSortKey::kRobustMean ||
                                     parameters.sort_by == GraspSortKey::kRobustP10)) {
    throw std::invalid_argument("sort_by: " + to_string(parameters.sort_by) +
                                " needs robust_samples > 0 (and robust_radius > 0)");
  }
}

std::string volume_out_of_reach(const ContactModel& model, int fingers) {
  if (model.metric != QualityMetric::kLinf) return "";
  long points = 1;
  for (int f = 0; f < fingers; ++f) points *= model.cone_edges + 1;
  if (points <= kMaxVolumePoints) return "";
  return "the L-infinity wrench space of " + std::to_string(fingers) + " contacts with " +
         std::to_string(model.cone_edges) + " edges has " + std::to_string(points) +
         " points, above " + std::to_string(kMaxVolumePoints) + ": its hull is out of reach";
}

double wrench_space_volume(const GraspProblem& problem, const Grasp& grasp, QhullQuality& hull) {
  const auto primitive = problem.wrenches(grasp);
  if (problem.model().metric == QualityMetric::kLinf) {
    return hull.volume(minkowski_wrenches(primitive, problem.model().cone_edges));
  }
  return hull.volume(primitive);
}

RobustEpsilon::RobustEpsilon(const GraspProblem& problem, double radius, EvaluatorKind kind)
    : problem_(problem), radius_(radius), evaluator_(make_evaluator(problem, kind)) {
  if (!(std::isfinite(radius) && radius > 0.0)) {
    throw std::invalid_argument("robust radius must be finite and > 0");
  }
  const Eigen::Matrix3Xd& positions = problem.points().positions;
  lo_ = positions.rowwise().minCoeff();
  cells_.reserve(static_cast<std::size_t>(positions.cols()));
  for (Eigen::Index i = 0; i < positions.cols(); ++i) {
    cells_.emplace_back(cell_key(positions.col(i)), static_cast<std::int32_t>(i));
  }
  std::sort(cells_.begin(), cells_.end());
  nearby_.resize(static_cast<std::size_t>(positions.cols()));
  known_.assign(static_cast<std::size_t>(positions.cols()), false);
}

namespace {

constexpr std::int64_t kCellBits = 21;  // cells per axis: 2^21, far beyond any object / radius
constexpr std::int64_t kCellMask = (std::int64_t{1} << kCellBits) - 1;

std::int64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return ((x & kCellMask) << (2 * kCellBits)) | ((y & kCellMask) << kCellBits) | (z & kCellMask);
}

}  // namespace

std::int64_t RobustEpsilon::cell_key(const Eigen::Vector3d& p, int dx, int dy, int dz) const {
  const Eigen::Vector3d cell = ((p - lo_) / radius_).array().floor();
  return pack(static_cast<std::int64_t>(cell.x()) + dx, static_cast<std::int64_t>(cell.y()) + dy,
              static_cast<std::int64_t>(cell.z()) + dz);
}

const std::vector<std::int32_t>& RobustEpsilon::nearby(std::int32_t i) {
  const auto slot = static_cast<std::size_t>(i);
  if (known_.at(slot)) return nearby_[slot];
  const Eigen::Matrix3Xd& positions = problem_.points().positions;
  const Eigen::Vector3d p = positions.col(i);
  std::vector<std::int32_t>& out = nearby_[slot];
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const std::int64_t key = cell_key(p, dx, dy, dz);
        auto it =
            std::lower_bound(cells_.begin(), cells_.end(), std::make_pair(key, std::int32_t{-1}));
        for (; it != cells_.end() && it->first == key; ++it) {
          if ((positions.col(it->second) - p).norm() <= radius_) out.push_back(it->second);
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  known_[slot] = true;
  return out;
}

std::pair<double, double> RobustEpsilon::evaluate(const Grasp& grasp, int samples, Random& rng) {
  epsilons_.clear();
  for (int s = 0; s < samples; ++s) {
    Grasp moved = grasp;
    for (auto& index : moved) {
      const auto& candidates = nearby(index);
      index = candidates[rng.uniform_index(candidates.size())];
    }
    epsilons_.push_back(moved.repeats_an_index() ? 0.0 : evaluator_->epsilon(moved));
  }
  const double mean = std::accumulate(epsilons_.begin(), epsilons_.end(), 0.0) /
                      static_cast<double>(epsilons_.size());
  // Nearest rank: the ceil(0.1 K)-th smallest.
  const auto rank = static_cast<std::size_t>(std::ceil(0.1 * static_cast<double>(samples)));
  const auto nth =
      epsilons_.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(rank, 1) - 1);
  std::nth_element(epsilons_.begin(), nth, epsilons_.end());
  return {mean, *nth};
}

std::vector<GraspMeasures> measure_grasps(const GraspProblem& problem,
                                          const std::vector<Grasp>& grasps,
                                          const MeasureParameters& parameters, EvaluatorKind kind,
                                          std::uint64_t seed, const KeepMeasuring& keep_going) {
  validate_measure_parameters(parameters, problem.model(),
                              grasps.empty() ? kDefaultFingers : grasps.front().fingers());
  std::vector<GraspMeasures> measures(grasps.size());
  const auto go_on = [&] { return !keep_going || keep_going(); };
  if (parameters.wants_volume() && !grasps.empty()) {
    QhullQuality hull;
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      if (!go_on()) return measures;
      measures[i].volume = wrench_space_volume(problem, grasps[i], hull);
    }
  }
  if (parameters.wants_robust() && !grasps.empty()) {
    RobustEpsilon robust(problem, parameters.robust_radius, kind);
    Random rng(seed);
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      if (!go_on()) return measures;
      const auto [mean, p10] = robust.evaluate(grasps[i], parameters.robust_samples, rng);
      measures[i].robust_mean = mean;
      measures[i].robust_p10 = p10;
    }
  }
  return measures;
}

}  // namespace graspga
