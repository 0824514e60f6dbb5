#pragma once
/// @file
/// Reference Ferrari-Canny quality: the convex hull of a wrench set by reentrant Qhull
/// (libqhull_r), then the distance from the origin to its nearest facet. Slow (a full 6D hull per
/// call) but simple enough to trust: it stays as the oracle for every faster evaluator.

#include <Eigen/Core>
#include <memory>
#include <string>

namespace graspga {

/// Epsilon at or below this is reported as 0 and "not force closure". The wrench coordinates are
/// O(1) (normal force 1, torques divided by the object's radius), so Qhull's facet offsets are
/// exact to about 1e-15; 1e-12 leaves three orders of margin for roundoff and nothing more.
inline constexpr double kForceClosureTolerance = 1e-12;

/// Outcome of one hull computation.
struct HullQuality {
  double epsilon = 0.0;     ///< Distance from the origin to the nearest facet if the origin is
                            ///< strictly inside (by more than kForceClosureTolerance), else 0.
  int facets = 0;           ///< Facets of the hull (0 when Qhull could not build it).
  bool degenerate = false;  ///< Qhull failed: the points span fewer than 6 dimensions.

  bool force_closure() const { return epsilon > 0.0; }
};

/// Owns one reentrant Qhull context; one instance per thread (instances are independent).
class QhullQuality {
 public:
  /// Qhull options used for every hull: default merging for precision (C-0, Qx in 6D) and no
  /// input scaling (QbB would change the answer). "Pp" silences precision warnings.
  static constexpr const char* kOptions = "qhull Pp";

  QhullQuality();
  ~QhullQuality();
  QhullQuality(const QhullQuality&) = delete;
  QhullQuality& operator=(const QhullQuality&) = delete;

  /// Epsilon of the hull of the given points in 6D.
  /// @param[in] wrenches  6 x K points; K < 7 is degenerate by definition.
  /// A degenerate set (fewer than 7 points, or all in a hyperplane) is not force closure: it
  /// returns epsilon 0 with `degenerate` set, never throws.
  HullQuality evaluate(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches);

  /// The 6D volume of the hull of the points: over the facets of the triangulated hull ("Qt"),
  /// the sum of the volumes |det(v1, ..., v6)| / 6! of the simplices they make with the origin,
  /// each counted negative when the origin is outside the facet. 0 for a degenerate set.
  double volume(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points);

  /// Qhull's own total volume of the same hull (qh_getarea: facet areas times their distances
  /// from an interior point), an independent computation that tests check volume() against.
  double qhull_volume(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points);

 private:
  struct Context;
  /// Builds the hull of the points with `options` and returns what `read` makes of it, or
  /// `degenerate` when Qhull cannot build it (fewer than 7 points, or a flat set).
  template <typename Read, typename Value>
  Value with_hull(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points,
                  std::vector<char>& options, Value degenerate, Read read);

  std::unique_ptr<Context> context_;
};

}  // namespace graspga
