#include "core/quality/expanding_polytope.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace graspga {

namespace {

// A new facet's plane is the member of the pencil of its two parents' planes (the visible facet
// and the hidden one across the horizon ridge) that passes through the new point. When the two
// parent normals nearly cancel in that combination, the plane is recomputed from the vertices.
constexpr double kPencilCancellation = 0.05;

// A pivot needs the point's weight on the vertex it replaces above this: the rank-one update
// divides by it (the planes of the result are checked against their vertices anyway).
constexpr double kPivotWeight = 1e-9;

// The answer's plane is recomputed from its vertices if it misses one by more than this
// (relative to the largest vertex norm).
constexpr double kPlaneResidual = 2e-16;

// Up to this many facets the nearest is found by a scan, which beats a heap on small polytopes.
constexpr int kHeapThreshold = 384;

}  // namespace

double PointSetSupport::support(const Wrench& direction, Wrench& point, std::int64_t& id) const {
  Eigen::Index best = 0;
  double value = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < points_.cols(); ++i) {
    const double dot = direction.dot(points_.col(i));
    if (dot > value) {
      value = dot;
      best = i;
    }
  }
  point = points_.col(best);
  id = best;
  return value;
}

ExpandingPolytope::ExpandingPolytope(int max_expansions, int max_facets)
    : max_expansions_(max_expansions), max_facets_(max_facets) {
  facets_.resize(1024);
  keys_.resize(1024);
  vertices_.reserve(64);
  ids_.reserve(64);
  heap_.reserve(4096);
  visible_.resize(1024);
  horizon_.resize(1024);
  queue_.reserve(1024);
}

void ExpandingPolytope::push(int facet) {
  heap_.emplace_back(facets_[static_cast<std::size_t>(facet)].offset, facet);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

bool ExpandingPolytope::set_plane_from_vertices(Facet& facet) const {
  double scale = 0.0;
  for (int v : facet.vertex) scale = std::max(scale, vertices_[static_cast<std::size_t>(v)].norm());
  const Wrench& base = vertices_[static_cast<std::size_t>(facet.vertex[0])];
  Eigen::Matrix<double, 6, 5> basis;
  for (int i = 0; i < 5; ++i) {
    Wrench d =
        vertices_[static_cast<std::size_t>(facet.vertex[static_cast<std::size_t>(i) + 1])] - base;
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < i; ++j) d -= basis.col(j).dot(d) * basis.col(j);
    }
    const double length = d.norm();
    if (!(length > 1e-13 * (scale + 1.0))) return false;
    basis.col(i) = d / length;
  }
  // The coordinate axis farthest from the facet's directions, with those projected out.
  Eigen::Index axis = 0;
  basis.rowwise().squaredNorm().minCoeff(&axis);
  Wrench normal = Wrench::Unit(axis);
  for (int pass = 0; pass < 2; ++pass) normal -= basis * (basis.transpose() * normal);
  normal.normalize();
  double offset = 0.0;
  for (int v : facet.vertex) offset += normal.dot(vertices_[static_cast<std::size_t>(v)]);
  offset /= 6.0;
  if (normal.dot(interior_) > offset) {  // the inner polytope's interior point is beneath
    normal = -normal;
    offset = -offset;
  }
  facet.normal = normal;
  facet.offset = offset;
  return true;
}

int ExpandingPolytope::nearest_facet() {
  if (!use_heap_ && facet_count_ > kHeapThreshold) {
    use_heap_ = true;
    heap_.clear();
    for (int f = 0; f < facet_count_; ++f) {
      if (facets_[static_cast<std::size_t>(f)].alive) push(f);
    }
  }
  if (!use_heap_) {
    // A scan of the packed keys; the first of equal offsets wins, as a heap's order would not.
    const double* const keys = keys_.data();
    int nearest = -1;
    double lowest = std::numeric_limits<double>::infinity();
    for (int f = 0; f < facet_count_; ++f) {
      const bool lower = keys[f] < lowest;
      lowest = lower ? keys[f] : lowest;
      nearest = lower ? f : nearest;
    }
    return nearest;
  }
  // Dead facets stay in the heap until they surface.
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const int candidate = heap_.back().second;
    heap_.pop_back();
    if (facets_[static_cast<std::size_t>(candidate)].alive) {
      // Still the nearest until the next point is added; keep it queued in case it survives.
      push(candidate);
      return candidate;
    }
  }
  return -1;
}

int ExpandingPolytope::pivot(const Wrench& point, Simplex6& simplex, const SimplexFacets& facets,
                             SimplexFacets& moved) const {
  // The simplex method's ratio test: with lambda the barycentric coordinates of the point and
  // mu those of the origin, the point replaces the vertex j of lambda_j > 0 that minimizes
  // mu_j / lambda_j, which keeps every weight of the origin >= 0. The point is beyond the nearest
  // facet (lambda < 0 on its opposite vertex), so that facet is one of those replaced.
  const Eigen::Matrix<double, 7, 7>& inverse = facets.barycentric;
  if (!(inverse.col(0).minCoeff() > 0.0)) return -1;  // the origin not strictly inside
  const Eigen::Matrix<double, 7, 1> lambda = inverse.col(0) + inverse.rightCols<6>() * point;
  int leave = -1;
  double ratio = 0.0;
  for (int j = 0; j < 7; ++j) {
    if (!(lambda(j) > kPivotWeight)) continue;
    const double r = inverse(j, 0) / lambda(j);
    if (leave < 0 || r < ratio) {
      leave = j;
      ratio = r;
    }
  }
  if (leave < 0) return -1;
  // Column `leave` of [1; simplex] becomes [1; point]: a rank-one change of the inverse.
  Eigen::Matrix<double, 7, 1> change = lambda / lambda(leave);
  change(leave) -= 1.0 / lambda(leave);
  moved.barycentric = inverse - change * inverse.row(leave);
  if (!facet_planes_from_barycentric(moved) ||
      !(moved.offsets.minCoeff() > facets.offsets.minCoeff())) {
    return -1;
  }
  const Wrench replaced = simplex.col(leave);
  simplex.col(leave) = point;
  check_facet_planes(simplex, moved);
  if (!moved.valid) {
    simplex.col(leave) = replaced;
    return -1;
  }
  return leave;
}

PolytopeDistance ExpandingPolytope::distance(const SupportFunction& support,
                                             const Simplex6& simplex,
                                             const std::array<std::int64_t, 7>& ids) {
  return distance(support, simplex, ids, simplex_facets(simplex));
}

PolytopeDistance ExpandingPolytope::distance(const SupportFunction& support,
                                             const Simplex6& start_simplex,
                                             const std::array<std::int64_t, 7>& start_ids,
                                             const SimplexFacets& start_facets) {
  PolytopeDistance result;
  facet_count_ = 0;
  vertices_.clear();
  ids_.clear();
  heap_.clear();
  use_heap_ = false;
  stamp_ = 0;

  const SimplexFacets* start = &start_facets;  // copied only by a pivot
  if (!start->valid) {
    result.failure = "flat starting simplex";
    return result;
  }
  Simplex6& simplex = simplex_;
  simplex = start_simplex;
  std::array<std::int64_t, 7> ids = start_ids;
  double scale = 0.0;
  for (int j = 0; j < 7; ++j) scale = std::max(scale, simplex.col(j).norm());
  slack_ = kNearSimplexGap * scale;
  if (!(start->offsets.minCoeff() >= -slack_)) {
    result.failure = "origin not in the starting simplex";
    return result;
  }

  // Pivots of the simplex itself: far cheaper than expansions, and each one that moves the
  // nearest facet away saves the polytope the facets it would have grown to get past it. The
  // support point along the last nearest facet is kept for the first expansion.
  Wrench point;
  std::int64_t id = 0;
  double value = 0.0;
  Eigen::Index pending = -1;  // the facet `point` is the support point of
  for (;;) {
    Eigen::Index k = 0;
    const double lowest = start->offsets.minCoeff(&k);
    value = support.support(start->normals.col(k), point, id);
    pending = k;
    if (result.pivots >= kMaxPivots || !std::isfinite(value) ||
        value - lowest <= kTolerance * std::max(scale, point.norm()) ||
        std::find(ids.begin(), ids.end(), id) != ids.end()) {
      break;
    }
    SimplexFacets& next = start == &pivoted_[0] ? pivoted_[1] : pivoted_[0];
    const int moved = pivot(point, simplex, *start, next);
    if (moved < 0) break;
    start = &next;
    ids[static_cast<std::size_t>(moved)] = id;
    scale = std::max(scale, point.norm());
    ++result.pivots;
  }

  for (int j = 0; j < 7; ++j) {
    vertices_.push_back(simplex.col(j));
    ids_.push_back(ids[static_cast<std::size_t>(j)]);
  }
  interior_ = simplex.rowwise().mean();
  reserve_facets(7);
  for (int k = 0; k < 7; ++k) {
    Facet& facet = facets_[static_cast<std::size_t>(facet_count_++)];
    int slot = 0;
    for (int j = 0; j < 7; ++j) {
      if (j == k) continue;
      facet.vertex[static_cast<std::size_t>(slot)] = j;    // ascending, as every facet's
      facet.neighbor[static_cast<std::size_t>(slot)] = j;  // facet j shares all but j and k
      facet.twin[static_cast<std::size_t>(slot)] = static_cast<std::int8_t>(k - (k > j));
      ++slot;
    }
    facet.normal = start->normals.col(k);
    facet.offset = start->offsets(k);
    keys_[static_cast<std::size_t>(facet_count_ - 1)] = facet.offset;
    facet.height = 0.0;
    facet.mark = 0;
    facet.alive = true;
  }

  for (;;) {
    const int nearest = nearest_facet();
    if (nearest < 0) {
      result.failure = "no facet left";
      break;
    }
    const Facet& facet = facets_[static_cast<std::size_t>(nearest)];
    if (nearest != pending) value = support.support(facet.normal, point, id);
    pending = -1;
    if (!std::isfinite(value)) {
      result.failure = "support value not finite";
      break;
    }
    scale = std::max(scale, point.norm());
    const double tolerance = kTolerance * scale;
    if (value - facet.offset <= tolerance) {
      // The facets' planes come from chains of pencils and rank-one updates: if the answer's
      // misses one of its own six vertices by more than kPlaneResidual, it is made anew from
      // them, so that the chain's rounding does not reach the result.
      double residual = 0.0;
      for (const int v : facet.vertex) {
        residual = std::max(
            residual,
            std::abs(facet.normal.dot(vertices_[static_cast<std::size_t>(v)]) - facet.offset));
      }
      Facet polished = facet;
      if (residual > kPlaneResidual * scale && !set_plane_from_vertices(polished)) {
        polished = facet;
      }
      result.certified = true;
      result.distance = polished.offset;
      result.normal = polished.normal;
      break;
    }
    if (result.expansions >= max_expansions_) {
      result.failure = "expansion limit";
      break;
    }
    if (std::find(ids_.begin(), ids_.end(), id) != ids_.end()) {
      result.failure = "support point already a vertex";  // lies beyond its own facet: rounding
      break;
    }
    ++result.expansions;
    const char* failure = add_point(nearest, point, id, tolerance);
    if (*failure != '\0') {
      result.failure = failure;
      break;
    }
  }
  result.facets_created = facet_count_;
  return result;
}

void ExpandingPolytope::reserve_facets(int more) {
  const auto needed = static_cast<std::size_t>(facet_count_ + more);
  if (facets_.size() < needed) facets_.resize(std::max(needed, 2 * facets_.size()));
  if (keys_.size() < facets_.size()) keys_.resize(facets_.size());
}

const char* ExpandingPolytope::add_point(int nearest, const Wrench& point, std::int64_t id,
                                         double tolerance) {
  const int slot = static_cast<int>(vertices_.size());  // the largest slot so far
  vertices_.push_back(point);
  ids_.push_back(id);
  ++stamp_;
  const int visible_mark = 2 * stamp_;
  const int hidden_mark = 2 * stamp_ + 1;

  // The visible facets form a ball around the nearest one (which the point is beyond); the
  // ridges from it to hidden facets are the horizon.
  // Without a branch per neighbour (their outcomes are unpredictable): every neighbour's height
  // is computed (the same value each time) and written to both lists, which grow only past
  // the facets that belong there.
  {
    Facet& seed = facets_[static_cast<std::size_t>(nearest)];
    seed.height = seed.normal.dot(point) - seed.offset;
    seed.mark = visible_mark;
  }
  std::size_t visible_count = 1;
  std::size_t horizon_count = 0;
  visible_[0] = nearest;
  for (std::size_t i = 0; i < visible_count; ++i) {
    if (visible_.size() < visible_count + 6) visible_.resize(2 * visible_.size() + 6);
    if (horizon_.size() < horizon_count + 6) horizon_.resize(2 * horizon_.size() + 6);
    const int current = visible_[i];
    const Facet& c = facets_[static_cast<std::size_t>(current)];
    for (int k = 0; k < 6; ++k) {
      const int other = c.neighbor[static_cast<std::size_t>(k)];
      Facet& g = facets_[static_cast<std::size_t>(other)];
      const double height = g.normal.dot(point) - g.offset;
      const bool was_visible = g.mark == visible_mark;
      const bool fresh = !was_visible & (g.mark != hidden_mark);
      const bool now_visible = fresh & (height > tolerance);
      const bool visible = was_visible | now_visible;
      g.height = height;
      g.mark = visible ? visible_mark : hidden_mark;
      visible_[visible_count] = other;
      visible_count += now_visible;
      horizon_[horizon_count] = {current, k};
      horizon_count += !visible;
    }
  }
  visible_count_ = static_cast<int>(visible_count);

  const int first = facet_count_;
  const auto count = static_cast<int>(horizon_count);
  if (first + count > max_facets_) return "facet limit";
  reserve_facets(count);
  facet_count_ += count;
  for (int n = 0; n < count; ++n) {
    const auto [current, k] = horizon_[static_cast<std::size_t>(n)];
    const int made = first + n;
    Facet& f = facets_[static_cast<std::size_t>(made)];
    Facet& v = facets_[static_cast<std::size_t>(current)];
    const int hidden = v.neighbor[static_cast<std::size_t>(k)];
    Facet& h = facets_[static_cast<std::size_t>(hidden)];
    // The horizon ridge keeps its ascending order and the new point, the largest slot, ends it.
    for (int j = 0; j < 5; ++j) {
      f.vertex[static_cast<std::size_t>(j)] = v.vertex[static_cast<std::size_t>(j + (j >= k))];
    }
    f.vertex[5] = slot;
    const int back = v.twin[static_cast<std::size_t>(k)];
    f.neighbor = {-1, -1, -1, -1, -1, hidden};
    f.twin[5] = static_cast<std::int8_t>(back);
    h.neighbor[static_cast<std::size_t>(back)] = made;
    h.twin[static_cast<std::size_t>(back)] = 5;
    v.neighbor[static_cast<std::size_t>(k)] = ~made;  // v dies; link_by_walking walks it
    // Pencil through the horizon ridge: -a_h (plane of v) + a_v (plane of h) vanishes on the
    // ridge (both planes do) and at the point; a_v > 0 >= a_h (up to the tolerance) keeps the
    // normal outward.
    const double av = v.height;
    const double ah = h.height;
    const Wrench combined = -ah * v.normal + av * h.normal;
    const double length = combined.norm();
    if (length >= kPencilCancellation * (std::abs(ah) + av)) {
      const double inverse = 1.0 / length;
      f.normal = combined * inverse;
      f.offset = (-ah * v.offset + av * h.offset) * inverse;
    } else if (!set_plane_from_vertices(f)) {
      return "flat new facet";
    }
    if (!(f.offset >= -slack_)) return "origin outside a new facet";
    keys_[static_cast<std::size_t>(made)] = f.offset;
    f.height = 0.0;
    f.mark = 0;
    f.alive = true;
  }
  for (int v = 0; v < visible_count_; ++v) {
    const int dead = visible_[static_cast<std::size_t>(v)];
    facets_[static_cast<std::size_t>(dead)].alive = false;
    keys_[static_cast<std::size_t>(dead)] = std::numeric_limits<double>::infinity();
  }
  const char* failure = link_new_facets(first);
  if (*failure != '\0') return failure;
  if (use_heap_) {
    for (int n = first; n < first + count; ++n) push(n);
  }
  return "";
}

const char* ExpandingPolytope::link_by_walking(int first) {
  // New facets meet across ridges made of the new point and a 3-face T of the horizon. Around T
  // the facets form a cycle; from the visible facet a new facet came from, walk that cycle
  // through visible facets (leaving each by the ridge that keeps T) until a horizon ridge: the
  // new facet on it is the neighbour. Visible facets hold ~new_facet on their horizon slots.
  // Each new facet walks all five of its ridges itself, rather than skipping those its partner
  // already linked (an unpredictable branch costs more than the walk): the two walks traverse
  // the same run of visible facets around T from its two ends, so they agree.
  // Vertex lists are ascending, so a vertex's slot follows from slots alone: dropping slot a
  // from a list moves slot b to b - (b > a); inserting at slot t moves r to r + (r >= t).
  const int count = facet_count_ - first;
  Facet* const facets = facets_.data();
  for (int n = first; n < first + count; ++n) {
    Facet& f = facets[n];
    const auto [source, k] = horizon_[static_cast<std::size_t>(n - first)];
    for (int i = 0; i < 5; ++i) {
      // In the source x: leave (f's vertex i) at slot out, other (x's vertex not in f) at k.
      const Facet* x = &facets[source];
      int out = i + (i >= k);
      int other = k;
      int next = 0;
      for (int guard = count + 7;; --guard) {
        next = x->neighbor[static_cast<std::size_t>(out)];
        if (next < 0) break;  // a horizon ridge: ~next is the new facet on it
        if (guard < 0) return "broken facet cycle";
        // next = T + {other, y}, y at slot `in`; leave next across the ridge without other.
        const int in = x->twin[static_cast<std::size_t>(out)];
        const int r = other - (other > out);
        out = r + (r >= in);
        other = in;
        x = &facets[next];
      }
      // The partner is T + {other} + new point: other sits at its ridge position.
      const int partner = ~next;
      const int back = other - (other > out);
      if (partner == n) return "broken facet cycle";
      f.neighbor[static_cast<std::size_t>(i)] = partner;
      f.twin[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(back);
    }
  }
  return "";
}

const char* ExpandingPolytope::link_by_ridge_keys(int first) {
  // The new facets on horizon ridges R and R' meet across T + new point exactly when R and R'
  // share the 3-face T, so each T (a 4-bit mask of vertex slots) is found twice among the new
  // facets' ridges: once it is stored, once it is matched. No walk and no branch on whether a
  // ridge is matched yet: an unmatched ridge links its facet to itself until the partner comes.
  const int count = facet_count_ - first;
  int bits = 6;
  while ((std::size_t{1} << bits) < static_cast<std::size_t>(20 * count)) ++bits;  // <= 1/4 full
  const std::size_t size = std::size_t{1} << bits;
  if (ridge_keys_.size() < size) ridge_keys_.resize(size);
  const std::size_t wrap = size - 1;
  const int shift = 64 - bits;
  if (++ridge_stamp_ == 0) {  // wrapped after 2^32 expansions: forget every entry
    for (RidgeKey& entry : ridge_keys_) entry.stamp = 0;
    ridge_stamp_ = 1;
  }
  Facet* const facets = facets_.data();
  RidgeKey* const table = ridge_keys_.data();
  int matched = 0;
  for (int n = first; n < first + count; ++n) {
    Facet& f = facets[n];
    std::uint64_t ridge = 0;  // the horizon ridge: the vertices before the new point
    for (int j = 0; j < 5; ++j) ridge |= std::uint64_t{1} << f.vertex[static_cast<std::size_t>(j)];
    for (int i = 0; i < 5; ++i) {
      const std::uint64_t key =
          ridge & ~(std::uint64_t{1} << f.vertex[static_cast<std::size_t>(i)]);
      std::size_t h = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
      while (table[h].stamp == ridge_stamp_ && table[h].key != key) h = (h + 1) & wrap;
      RidgeKey& entry = table[h];
      const bool found = entry.stamp == ridge_stamp_;
      const int partner = found ? entry.facet : n;
      const int back = found ? entry.slot : i;
      f.neighbor[static_cast<std::size_t>(i)] = partner;
      f.twin[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(back);
      facets[partner].neighbor[static_cast<std::size_t>(back)] = n;
      facets[partner].twin[static_cast<std::size_t>(back)] = static_cast<std::int8_t>(i);
      // A matched key stays in the table (probe chains run through it) under a key no 3-face
      // has, so that a third ridge on the same T would be stored, and counted, as unmatched.
      entry.key = found ? ~std::uint64_t{0} : key;
      entry.facet = n;
      entry.slot = i;
      entry.stamp = ridge_stamp_;
      matched += found;
    }
  }
  if (2 * matched != 5 * count) return "broken facet cycle";
  return "";
}

const char* ExpandingPolytope::link_new_facets(int first) {
  const char* failure = vertices_.size() <= 64 ? link_by_ridge_keys(first) : link_by_walking(first);
  if (*failure != '\0') return failure;
  const int count = facet_count_ - first;
  Facet* const facets = facets_.data();

  // One horizon, not several: the new facets must be connected through their shared ridges.
  // Up to three visible facets, connected (they were found through their ridges), always make a
  // ball, whose boundary is one sphere: a second simplex meets the first in a ridge, and a
  // third meets their union in one ridge or in two that share its 3-face with the other two.
  if (visible_count_ <= 3) return "";
  // Branch-free: each neighbour is written to the queue, which only grows past unseen ones.
  queue_.resize(static_cast<std::size_t>(count) + 5);
  int* const queue = queue_.data();
  const int mark = 2 * stamp_;  // the visible mark, never carried by a new facet
  facets[first].mark = mark;
  queue[0] = first;
  int size = 1;
  for (int i = 0; i < size && size <= count; ++i) {
    const Facet& f = facets[queue[i]];
    for (int j = 0; j < 5; ++j) {
      const int other = f.neighbor[static_cast<std::size_t>(j)];
      Facet& g = facets[other];
      const bool unseen = g.mark != mark;
      g.mark = mark;
      queue[size] = other;
      size += unseen;
    }
  }
  if (size != count) return "horizon in several pieces";
  return "";
}

void ExpandingPolytope::inner_polytope(Wrenches& normals, Eigen::VectorXd& offsets,
                                       Wrenches& vertices) const {
  int alive = 0;
  for (int f = 0; f < facet_count_; ++f) alive += facets_[static_cast<std::size_t>(f)].alive;
  normals.resize(6, alive);
  offsets.resize(alive);
  int c = 0;
  for (int i = 0; i < facet_count_; ++i) {
    const Facet& f = facets_[static_cast<std::size_t>(i)];
    if (!f.alive) continue;
    normals.col(c) = f.normal;
    offsets(c) = f.offset;
    ++c;
  }
  vertices.resize(6, static_cast<Eigen::Index>(vertices_.size()));
  for (std::size_t j = 0; j < vertices_.size(); ++j) {
    vertices.col(static_cast<Eigen::Index>(j)) = vertices_[j];
  }
}

}  // namespace graspga
