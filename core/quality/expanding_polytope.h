#pragma once
/// @file
/// Exact distance from the origin to the boundary of a 6D convex polytope that holds it, given
/// only the polytope's support function: the expanding polytope algorithm (EPA). An inner
/// polytope (initially a simplex around the origin) grows by the support point along the normal
/// of its nearest facet until that facet is also a supporting hyperplane of the whole polytope.
/// Its nearest facet distance d is then both a lower bound (the inner polytope is inside) and an
/// upper bound (no point lies beyond the facet's hyperplane): the Ferrari-Canny epsilon, without
/// the full hull. Before it grows, the simplex itself is pivoted (the simplex method's ratio
/// test puts the support point in place of a vertex, keeping the origin inside) while that moves
/// its nearest facet away: a pivot costs a rank-one update where an expansion costs a dozen
/// facets. Each step is the beneath-beyond update of an incremental hull (visible facets
/// replaced by cones from the new point over their horizon ridges), restricted to what is needed.
/// New facet planes come from the pencil of their two parents' planes (exact, O(d)), and the
/// answer's plane is made anew from its own vertices if that chain left it off them by more than
/// rounding. New facets sharing a 3-face are paired by the 3-face's vertex-slot mask (up to 64
/// vertices) or by walking the dying facets around it. The bookkeeping avoids data-dependent
/// branches, which cost more than the arithmetic here. Wrench sets are degenerate (each
/// contact's m edge wrenches are coplanar), so points within kTolerance of a facet's plane count
/// as beneath it and triangulated facets may be coplanar.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/quality/origin_containment.h"

namespace graspga {

/// Support function of a convex polytope in 6D.
class SupportFunction {
 public:
  virtual ~SupportFunction() = default;

  /// The polytope's farthest point along a direction.
  /// @param[in]  direction  unit 6-vector u.
  /// @param[out] point      a point p of the polytope maximizing u . p (ties: any of them).
  /// @param[out] id         names the point: the same point always gets the same id.
  /// @return u . p.
  virtual double support(const Wrench& direction, Wrench& point, std::int64_t& id) const = 0;
};

/// Support function of the convex hull of the columns of a 6 x K matrix; the id is the column.
class PointSetSupport final : public SupportFunction {
 public:
  /// @param points  6 x K, K >= 1; must outlive this object.
  explicit PointSetSupport(const Eigen::Ref<const Wrenches>& points) : points_(points) {}
  double support(const Wrench& direction, Wrench& point, std::int64_t& id) const override;

 private:
  Eigen::Ref<const Wrenches> points_;
};

/// Result of ExpandingPolytope::distance().
struct PolytopeDistance {
  bool certified = false;  ///< True: `distance` is exact (see ExpandingPolytope::kTolerance).
  double distance = 0.0;   ///< Signed distance from the origin to the polytope's boundary
                           ///< (<= 0: the origin is on it or outside).
  Wrench normal = Wrench::Zero();  ///< Unit outward normal of the nearest facet.
  int pivots = 0;                  ///< Vertices of the starting simplex replaced first.
  int expansions = 0;              ///< Support points added to the (pivoted) simplex.
  int facets_created = 0;          ///< Facets made in all (the starting 7 included).
  const char* failure = "";        ///< Why it could not certify (empty when certified).
};

/// Scratch space of EPA: buffers grow to the largest polytope seen and are reused, so repeated
/// calls do not allocate. One instance per thread.
class ExpandingPolytope {
 public:
  /// A support point at most this far (relative to the largest vertex norm) beyond the nearest
  /// facet certifies it, and a facet is visible from a point only if the point is farther than
  /// this beyond it. The answer is then exact to kTolerance * scale absolute (1e-13 on wrenches,
  /// against a 1e-4 smallest epsilon of random grasps: 1e-9 relative in the worst case; measured
  /// against Qhull, the error is ~2e-16 absolute).
  static constexpr double kTolerance = 1e-13;

  /// Simplex pivots tried before the polytope starts to grow (see distance()).
  static constexpr int kMaxPivots = 3;

  /// @param max_expansions  support points added before giving up (uncertified).
  /// @param max_facets      facets made before giving up (uncertified).
  explicit ExpandingPolytope(int max_expansions = 100000, int max_facets = 4000000);

  /// Distance from the origin to the boundary of the polytope of `support`.
  /// @param[in] support  the polytope; it must contain the simplex.
  /// @param[in] simplex  6 x 7 affinely independent polytope points whose simplex holds the
  ///                     origin, or misses it by at most kNearSimplexGap * scale (all facet
  ///                     offsets >= that). The distance is then signed: <= 0 (to kTolerance)
  ///                     means the origin is on the polytope's boundary or outside it.
  /// @param[in] ids      the support ids of the simplex vertices.
  /// Never throws: anything it cannot certify (a flat simplex, the origin not inside, facet
  /// topology broken by rounding, a limit reached) is returned with certified = false.
  PolytopeDistance distance(const SupportFunction& support, const Simplex6& simplex,
                            const std::array<std::int64_t, 7>& ids);

  /// As above, with the simplex's facets already known (say from OriginContainment::facets());
  /// !facets.valid is a flat starting simplex.
  PolytopeDistance distance(const SupportFunction& support, const Simplex6& simplex,
                            const std::array<std::int64_t, 7>& ids, const SimplexFacets& facets);

  /// The facets of the last call's final inner polytope, for tests: 6 x F unit outward normals
  /// and their F offsets, plus the 6 x V vertices.
  void inner_polytope(Wrenches& normals, Eigen::VectorXd& offsets, Wrenches& vertices) const;

 private:
  struct alignas(64) Facet {          // topology in the first cache line, geometry in the second
    std::array<int, 6> vertex;        // vertex slots, ascending
    std::array<int, 6> neighbor;      // facet across the ridge opposite vertex[k]
    std::array<std::int8_t, 6> twin;  // slot of this facet in neighbor[k]
    int mark;                         // visibility stamp of the point being added
    bool alive;
    Wrench normal;
    double offset;
    double height;  // normal . point - offset of the point being added
  };

  int pivot(const Wrench& point, Simplex6& simplex, const SimplexFacets& facets,
            SimplexFacets& moved) const;
  void push(int facet);
  int nearest_facet();
  void reserve_facets(int more);
  bool set_plane_from_vertices(Facet& facet) const;
  const char* add_point(int nearest, const Wrench& point, std::int64_t id, double tolerance);
  const char* link_new_facets(int first);
  const char* link_by_ridge_keys(int first);
  const char* link_by_walking(int first);

  int max_expansions_;
  int max_facets_;
  std::vector<Facet> facets_;  // a pool: the first facet_count_ are this call's
  std::vector<double> keys_;   // per facet: its offset while alive, +infinity once dead
  int facet_count_ = 0;
  bool use_heap_ = false;
  std::vector<Wrench> vertices_;
  std::vector<std::int64_t> ids_;
  std::vector<std::pair<double, int>> heap_;
  std::vector<int> visible_;                  // the first visible_count_ are the visible facets
  std::vector<std::pair<int, int>> horizon_;  // (visible facet, slot of the non-visible neighbor)
  int visible_count_ = 0;
  std::vector<int> queue_;
  struct RidgeKey {  // a 3-face of the horizon, by vertex slots, and the new facet that has it
    std::uint64_t key;
    int facet;
    int slot;
    std::uint32_t stamp;
  };
  std::vector<RidgeKey> ridge_keys_;  // open addressing; entries of older stamps are empty
  std::uint32_t ridge_stamp_ = 0;
  Simplex6 simplex_;          // the starting simplex as pivoted
  SimplexFacets pivoted_[2];  // its facets after a pivot, taking turns
  Wrench interior_;           // centroid of the starting simplex: inside every inner polytope
  double slack_ = 0.0;        // how far outside a facet the origin may be (kNearSimplexGap scale)
  int stamp_ = 0;
};

}  // namespace graspga
