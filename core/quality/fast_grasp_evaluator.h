#pragma once
/// @file
/// The exact fast evaluator: the same epsilon as QhullGraspEvaluator without building the hull.
/// A grasp goes through (1) a friction-cone hemisphere test on the D normals (D = 3, 4 or 5
/// fingers), which rejects over half of random grasps in about a hundred flops; (2)
/// OriginContainment (Wolfe) on the 4m primitive wrenches, which certifies "outside" or returns a
/// simplex around the origin; (3) for epsilon, ExpandingPolytope from that simplex, on the
/// primitive wrenches (L1) or on the Minkowski support function (L-infinity, without forming its
/// (m+1)^D points). Whatever a stage cannot certify goes to the Qhull reference, and is counted.

#include <cstdint>
#include <memory>

#include "core/quality/expanding_polytope.h"
#include "core/quality/grasp_evaluator.h"
#include "core/quality/origin_containment.h"

namespace graspga {

/// How the evaluations of a FastGraspEvaluator ended, cumulative since construction (or
/// reset_counters()).
struct FastEvaluatorCounters {
  std::int64_t evaluations = 0;          ///< Calls of epsilon() and force_closure().
  std::int64_t repeated_index = 0;       ///< Grasps repeating an index (0 without any test).
  std::int64_t cone_rejections = 0;      ///< Not force closure by the hemisphere test.
  std::int64_t wolfe_rejections = 0;     ///< Not force closure by OriginContainment.
  std::int64_t force_closure = 0;        ///< Force-closure verdicts.
  std::int64_t polytope_runs = 0;        ///< ExpandingPolytope runs.
  std::int64_t polytope_expansions = 0;  ///< Support points they added, in all.
  std::int64_t fallbacks = 0;            ///< Grasps answered by the Qhull reference instead.
};

/// Exact epsilon (equal to the Qhull reference to ~1e-15 absolute, 1e-13 at worst) and
/// force-closure test, without allocation per evaluation once its scratch has grown. Verdicts
/// equal the reference's except where the true epsilon is at kForceClosureTolerance (1e-12).
/// Not thread-safe: clone() one per thread.
class FastGraspEvaluator final : public GraspEvaluator {
 public:
  /// Where a contact's m edge wrenches and unit normal come from. Both give the same bits.
  enum class EdgeStorage {
    kAuto,      ///< kTable up to kTableBytes of table, else kOnDemand.
    kTable,     ///< every point's, computed once (48 m + 24 bytes a point, shared with clones)
    kOnDemand,  ///< each contact's when a grasp needs it: memory independent of N
  };
  /// The largest table kAuto builds: 64 MiB, 166,000 points at m = 8 (a 10^6-point scan
  /// would take 408 MB and gain nothing: its grasps seldom meet a point twice).
  static constexpr std::int64_t kTableBytes = std::int64_t{64} << 20;

  /// @param problem  must outlive the evaluator.
  explicit FastGraspEvaluator(const GraspProblem& problem,
                              EdgeStorage storage = EdgeStorage::kAuto);
  ~FastGraspEvaluator() override;

  /// Ferrari-Canny epsilon under the problem's metric; 0 if not force closure or an index
  /// repeats. Bit-identical for every order of the same indices.
  /// @throws std::out_of_range for an index outside the point set.
  double epsilon(const Grasp& grasp) override;

  /// epsilon(grasp) > 0, decided without computing epsilon unless the simplex found around the
  /// origin has a facet within 1e-12 of it (then ExpandingPolytope decides).
  /// @throws std::out_of_range for an index outside the point set.
  bool force_closure(const Grasp& grasp);

  std::unique_ptr<GraspEvaluator> clone() const override;

  /// The unit outward normal of the nearest facet found by the last epsilon() that ran the
  /// expanding polytope (a direction u whose support value is that epsilon); zero when the last
  /// call did not (no force closure, or the reference evaluator decided).
  const Wrench& last_facet_normal() const { return last_facet_normal_; }

  const FastEvaluatorCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = FastEvaluatorCounters{}; }

 private:
  struct Table;
  // kSimplex: the origin is in simplex_ (or near it), whose facets are in simplex_facets_.
  enum class Verdict { kOutside, kSimplex, kUndecided };

  FastGraspEvaluator(const GraspProblem& problem, std::shared_ptr<const Table> table);
  Verdict classify(const Grasp& grasp);
  bool cones_in_open_hemisphere(const Grasp& grasp) const;
  Eigen::Vector3d unit_normal(Eigen::Index point) const;
  double polytope_epsilon(const Grasp& grasp);
  double reference_epsilon(const Grasp& grasp);

  const GraspProblem& problem_;
  std::shared_ptr<const Table> table_;
  Wrenches wrenches_;  // 6 x 4m primitive wrenches of the grasp being evaluated
  Simplex6 simplex_;
  SimplexFacets simplex_facets_;
  std::array<std::int64_t, 7> simplex_ids_{};
  ContainmentResult containment_result_;
  OriginContainment containment_;
  ExpandingPolytope polytope_;
  std::unique_ptr<QhullGraspEvaluator> reference_;
  FastEvaluatorCounters counters_;
  Wrench last_facet_normal_ = Wrench::Zero();
};

}  // namespace graspga
