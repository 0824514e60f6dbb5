#include "core/quality/fast_grasp_evaluator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/quality/minkowski_support.h"

namespace graspga {

namespace {

// Slack of the hemisphere test: a cone counts as beyond the separating plane only if it clears
// it by this much, so rounding can never turn a boundary grasp into a rejection.
constexpr double kConeSlack = 1e-12;

}  // namespace

/// What a problem fixes for every grasp: each point's m edge wrenches, exactly as
/// contact_wrenches() makes them for the reference, and its unit normal (tabulated or not).
struct FastGraspEvaluator::Table {
  int m = 0;
  bool tabulated = false;
  Wrenches edges;                 // tabulated: 6 x (N m), point p in columns [p m, (p + 1) m)
  Eigen::Matrix3Xd unit_normals;  // tabulated: 3 x N
  double cone_sine = 0.0;         // sine of the widest cone half-angle about a unit normal
};

FastGraspEvaluator::FastGraspEvaluator(const GraspProblem& problem, EdgeStorage storage)
    : FastGraspEvaluator(problem, [&problem, storage] {
        auto table = std::make_shared<Table>();
        const ContactModel& model = problem.model();
        const Eigen::Matrix3Xd& normals = problem.points().normals;
        table->m = model.cone_edges;
        const std::int64_t bytes = problem.size() * (48 * std::int64_t{table->m} + 24);
        table->tabulated = storage == EdgeStorage::kTable ||
                           (storage == EdgeStorage::kAuto && bytes <= kTableBytes);
        if (table->tabulated) {
          table->edges.resize(6, problem.size() * table->m);
          table->unit_normals.resize(3, problem.size());
        }
        const double mu = model.friction_coefficient();
        for (Eigen::Index p = 0; p < problem.size(); ++p) {
          const double length = normals.col(p).norm();
          if (table->tabulated) {
            contact_wrenches(problem.points().positions.col(p), normals.col(p), problem.frame(),
                             model, table->edges.middleCols(p * table->m, table->m));
            table->unit_normals.col(p) = normals.col(p) / length;
          }
          // Normals are unit only to 1e-6: the edges n + mu (cos t1 + sin t2) have t1 unit and
          // |t2| = |n|, so about the unit normal the pyramid lies in a cone of tangent
          // mu max(1, |n|) / |n|.
          const double tangent = mu * std::max(1.0, length) / length;
          table->cone_sine =
              std::max(table->cone_sine, tangent / std::sqrt(1.0 + tangent * tangent));
        }
        return std::shared_ptr<const Table>(std::move(table));
      }()) {}

FastGraspEvaluator::FastGraspEvaluator(const GraspProblem& problem,
                                       std::shared_ptr<const Table> table)
    : problem_(problem),
      table_(std::move(table)),
      wrenches_(6, kDefaultFingers * table_->m),
      reference_(std::make_unique<QhullGraspEvaluator>(problem)) {}

FastGraspEvaluator::~FastGraspEvaluator() = default;

std::unique_ptr<GraspEvaluator> FastGraspEvaluator::clone() const {
  return std::unique_ptr<GraspEvaluator>(new FastGraspEvaluator(problem_, table_));
}

Eigen::Vector3d FastGraspEvaluator::unit_normal(Eigen::Index point) const {
  if (table_->tabulated) return table_->unit_normals.col(point);
  const auto normal = problem_.points().normals.col(point);
  return normal / normal.norm();
}

bool FastGraspEvaluator::cones_in_open_hemisphere(const Grasp& grasp) const {
  // A unit a with a . n_c <= -sin(half-angle) for every unit normal puts each whole friction
  // cone (circumscribing its pyramid) in a . f <= 0, so (a, 0) separates all primitive wrenches.
  // Such an a exists iff one of these candidates works: the caps {a . n_c <= -s} are convex,
  // so their intersection, when not empty, holds a cap centre or a crossing of two cap circles.
  const int fingers = grasp.fingers();
  Eigen::Vector3d n[kMaxFingers];
  for (int c = 0; c < fingers; ++c) {
    n[c] = unit_normal(grasp[static_cast<std::size_t>(c)]);
  }
  const double s = table_->cone_sine;
  const double bound = -(s + kConeSlack);
  const auto separates = [&](const Eigen::Vector3d& a) {
    for (int c = 0; c < fingers; ++c) {
      if (!(a.dot(n[c]) <= bound)) return false;
    }
    return true;
  };
  Eigen::Vector3d sum = n[0];
  for (int c = 1; c < fingers; ++c) sum += n[c];
  const double length = sum.norm();
  if (length > 0.0 && separates(-sum / length)) return true;
  for (int c = 0; c < fingers; ++c) {
    if (separates(-n[c])) return true;
  }
  const double rim = s + 2.0 * kConeSlack;
  for (int i = 0; i < fingers; ++i) {
    for (int j = i + 1; j < fingers; ++j) {
      // a = alpha (n_i + n_j) + beta c, c the unit normal of both, a . n_i = a . n_j = -rim.
      const double cosine = n[i].dot(n[j]);
      const Eigen::Vector3d cross = n[i].cross(n[j]);
      const double cross_length = cross.norm();
      if (!(cross_length > 1e-9)) continue;  // parallel: the cap centres decided it
      const double beta2 = 1.0 - 2.0 * rim * rim / (1.0 + cosine);
      if (!(beta2 >= 0.0)) continue;
      const Eigen::Vector3d base = (-rim / (1.0 + cosine)) * (n[i] + n[j]);
      const Eigen::Vector3d side = (std::sqrt(beta2) / cross_length) * cross;
      if (separates(base + side) || separates(base - side)) return true;
    }
  }
  return false;
}

FastGraspEvaluator::Verdict FastGraspEvaluator::classify(const Grasp& grasp) {
  for (const auto index : grasp) {
    if (index < 0 || index >= problem_.size()) {
      throw std::out_of_range("grasp index " + std::to_string(index) + " is outside the " +
                              std::to_string(problem_.size()) + " points");
    }
  }
  ++counters_.evaluations;
  if (has_repeated_index(grasp)) {
    ++counters_.repeated_index;
    return Verdict::kOutside;
  }
  if (cones_in_open_hemisphere(grasp)) {
    ++counters_.cone_rejections;
    return Verdict::kOutside;
  }
  // The contacts in ascending order, so that epsilon is a function of the unordered grasp to
  // the last bit (the searches compare fitness for exact ties).
  const Grasp sorted = grasp.sorted();
  const int m = table_->m;
  const int fingers = grasp.fingers();
  if (wrenches_.cols() != fingers * m) wrenches_.resize(6, fingers * m);
  for (int c = 0; c < fingers; ++c) {
    const Eigen::Index point = sorted[static_cast<std::size_t>(c)];
    if (table_->tabulated) {
      wrenches_.middleCols(c * m, m) = table_->edges.middleCols(point * m, m);
    } else {
      contact_wrenches(problem_.points().positions.col(point), problem_.points().normals.col(point),
                       problem_.frame(), problem_.model(), wrenches_.middleCols(c * m, m));
    }
  }
  containment_result_ = containment_.test(wrenches_);
  switch (containment_result_.verdict) {
    case Containment::kOutside:
      ++counters_.wolfe_rejections;
      return Verdict::kOutside;
    case Containment::kUndecided:
      return Verdict::kUndecided;
    case Containment::kInside:
    case Containment::kNearSimplexBoundary:
      break;
  }
  for (int j = 0; j < 7; ++j) {
    const int column = containment_result_.simplex[static_cast<std::size_t>(j)];
    simplex_.col(j) = wrenches_.col(column);
    simplex_ids_[static_cast<std::size_t>(j)] = column;
  }
  // Its facets, which both callers need: from Wolfe's own factors, or, if those are not
  // accurate enough, anew from the vertices.
  containment_.facets(simplex_facets_);
  if (!simplex_facets_.valid) simplex_facets_ = simplex_facets(simplex_);
  return Verdict::kSimplex;
}

double FastGraspEvaluator::reference_epsilon(const Grasp& grasp) {
  ++counters_.fallbacks;
  return reference_->epsilon(grasp);
}

double FastGraspEvaluator::polytope_epsilon(const Grasp& grasp) {
  ++counters_.polytope_runs;
  last_facet_normal_.setZero();
  const SimplexFacets& facets = simplex_facets_;
  PolytopeDistance result;
  if (problem_.model().metric == QualityMetric::kL1) {
    result = polytope_.distance(PointSetSupport(wrenches_), simplex_, simplex_ids_, facets);
  } else {
    const MinkowskiSupport support(wrenches_, table_->m);
    std::array<std::int64_t, 7> ids{};
    for (std::size_t j = 0; j < ids.size(); ++j) {
      ids[j] = support.id_of_primitive(static_cast<int>(simplex_ids_[j]));
    }
    result = polytope_.distance(support, simplex_, ids, facets);
  }
  counters_.polytope_expansions += result.expansions;
  if (!result.certified) return reference_epsilon(grasp);
  last_facet_normal_ = result.normal;
  return result.distance > kForceClosureTolerance ? result.distance : 0.0;
}

double FastGraspEvaluator::epsilon(const Grasp& grasp) {
  last_facet_normal_.setZero();
  double epsilon = 0.0;
  switch (classify(grasp)) {
    case Verdict::kOutside:
      return 0.0;
    case Verdict::kUndecided:
      epsilon = reference_epsilon(grasp);
      break;
    case Verdict::kSimplex:
      epsilon = polytope_epsilon(grasp);
      break;
  }
  counters_.force_closure += epsilon > 0.0;
  return epsilon;
}

bool FastGraspEvaluator::force_closure(const Grasp& grasp) {
  bool closure = false;
  switch (classify(grasp)) {
    case Verdict::kOutside:
      return false;
    case Verdict::kUndecided:
      closure = reference_epsilon(grasp) > 0.0;
      break;
    case Verdict::kSimplex: {
      // The simplex is inside the hull: its nearest facet bounds epsilon from below.
      closure = simplex_facets_.valid && simplex_facets_.offsets.minCoeff() > kForceClosureTolerance
                    ? true
                    : polytope_epsilon(grasp) > 0.0;
      break;
    }
  }
  counters_.force_closure += closure;
  return closure;
}

}  // namespace graspga
