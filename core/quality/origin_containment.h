#pragma once
/// @file
/// Exact test of whether the origin lies strictly inside the convex hull of points in 6D, without
/// building the hull: Wolfe's minimum-norm-point algorithm (Wolfe 1976, "Finding the nearest
/// point in a polytope"), stopped as soon as the answer is known. "Outside" is certified by a
/// direction u with u . p_i < 0 for every point; "inside" by 7 of the points whose simplex holds
/// the origin in its interior, which is also the starting simplex of ExpandingPolytope.

#include <Eigen/Core>
#include <array>

namespace graspga {

/// 6 x K points (wrenches), one per column.
using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;
/// One 6D point or direction.
using Wrench = Eigen::Matrix<double, 6, 1>;

/// Vertices of a 6-simplex, one per column.
using Simplex6 = Eigen::Matrix<double, 6, 7>;

/// What OriginContainment::test() found.
enum class Containment {
  kOutside,  ///< Not strictly inside: a direction u has u . p_i <= 0 for all i (with u . p_i < 0
             ///< when the origin is farther than kContainmentGap from the hull).
  kInside,   ///< The simplex of `ContainmentResult::simplex` holds the origin in its interior.
  kNearSimplexBoundary,  ///< The simplex holds the origin on its boundary, or misses it by at
                         ///< most kNearSimplexGap: the origin is in (or that near) the hull of
                         ///< fewer than 7 of the points. Strictly inside the hull or not is then
                         ///< for ExpandingPolytope to decide, started from this simplex.
  kUndecided,            ///< Numerical trouble away from the origin (a step without progress, the
                         ///< iteration cap) or NaN: ask a reference (Qhull).
};

/// The origin within this distance of the hull (relative to the largest point norm) is treated
/// as on its boundary, i.e. not strictly inside. Far below kForceClosureTolerance (1e-12).
inline constexpr double kContainmentGap = 1e-14;

/// How far (relative to the largest point norm) the simplex of kNearSimplexBoundary may miss
/// the origin: where rounding stalls Wolfe's iterations, far above their noise (1e-16 absolute)
/// and far below the distances of grasps that are not near the boundary.
inline constexpr double kNearSimplexGap = 1e-8;

/// Outcome of one containment test.
struct ContainmentResult {
  Containment verdict = Containment::kUndecided;
  std::array<int, 7> simplex{};  ///< kInside, kNearSimplexBoundary: column indices of the 7
                                 ///< affinely independent simplex vertices.
  int iterations = 0;            ///< Wolfe steps (major and minor cycles) taken.
};

/// The facet hyperplanes of a 6-simplex: facet k (opposite vertex k) is {x : normal.col(k) . x =
/// offset(k)}, with unit outward normals, so offset(k) is the signed distance of the origin to
/// it (> 0 inside). All offsets > 0 is the certificate that the origin is strictly inside.
struct SimplexFacets {
  Eigen::Matrix<double, 6, 7> normals;
  Eigen::Matrix<double, 7, 1> offsets;
  /// The barycentric map: row k of barycentric * [1; x] is x's weight on vertex k.
  Eigen::Matrix<double, 7, 7> barycentric;
  bool valid = false;  ///< False if the vertices are affinely dependent (to rounding).
};

/// Facets of the simplex with the given vertices. Never throws; a flat simplex gives !valid.
SimplexFacets simplex_facets(const Simplex6& vertices);

/// Facets of `vertices` from `facets.barycentric`, already set to their barycentric map (say by
/// a rank-one update after one vertex moved): valid only if every plane passes through its six
/// vertices to rounding, so an inaccurate map is refused rather than used.
void facets_from_barycentric(const Simplex6& vertices, SimplexFacets& facets);

/// The two halves of facets_from_barycentric(): the planes alone (false, and !valid, if a
/// gradient vanishes), and then the check that sets `valid` when every plane passes through its
/// six vertices.
bool facet_planes_from_barycentric(SimplexFacets& facets);
void check_facet_planes(const Simplex6& vertices, SimplexFacets& facets);

/// Scratch space of the containment test; one instance per thread, no allocation per call.
class OriginContainment {
 public:
  /// Wolfe steps before giving up with kUndecided (a 6D corral never needs more than a few dozen).
  static constexpr int kMaxIterations = 200;

  /// Decides whether the origin is strictly inside conv(points).
  /// @param[in] points  6 x K points; K < 7 (no full-dimensional hull) or all points zero is
  ///                    kOutside. Non-finite coordinates give kUndecided.
  ContainmentResult test(const Eigen::Ref<const Wrenches>& points);

  /// Facets of the simplex the last test() found (kInside, kNearSimplexBoundary), vertices in
  /// ContainmentResult::simplex order, from the test's own QR factors: a triangular solve where
  /// simplex_facets() inverts a 7 x 7 matrix, and checked the same way. Not valid if the
  /// factors are not accurate enough, or the last test found no simplex.
  /// @param[out] facets  written in place (no copy of the 98 numbers), valid or not.
  void facets(SimplexFacets& facets) const;

 private:
  // The corral of Wolfe's algorithm: affinely independent points with convex weights. Columns
  // of q_ are an orthonormal basis of the differences p_j - p_base, r_inverse_ the inverse of
  // the matching triangle R.
  bool append_column(const double* point);
  bool rebuild(const Eigen::Ref<const Wrenches>& points);
  bool affine_minimizer(std::array<double, 7>& coefficients) const;
  enum class Completion { kDone, kFlat, kFailed };
  Completion complete_simplex(const Eigen::Ref<const Wrenches>& points);

  int size_ = 0;
  std::array<int, 7> index_{};
  std::array<double, 7> weight_{};
  Eigen::Matrix<double, 6, 7> corral_;  // corral points, column j of index_[j]
  Eigen::Matrix<double, 6, 6> q_;
  Eigen::Matrix<double, 6, 6> r_inverse_;     // upper triangular, zeros below
  std::array<double, 6> base_coordinates_{};  // Q^T c_0
  double scale_ = 1.0;
  bool found_simplex_ = false;  // the last test() ended with a 7-point corral
};

}  // namespace graspga
