#include "core/quality/origin_containment.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspga {

namespace {

constexpr int kDim = 6;

// A new corral point whose difference from the base keeps less than this fraction of its length
// after projection is affinely dependent on the corral (to rounding): Wolfe cannot proceed.
constexpr double kDependence = 1e-12;

// Gram-Schmidt runs a second pass when the first leaves less than this fraction of the length.
constexpr double kReorthogonalize = 0.7071067811865476;  // 1 / sqrt(2)

// Facet planes of a simplex must pass through their vertices to this (relative) accuracy.
constexpr double kFacetResidual = 1e-11;

/// inverse = [1 ... 1; vertices]^-1 by Gauss-Jordan elimination with partial pivoting (a tiny
/// fixed size, where this beats Eigen's blocked LU several times). False if a pivot vanishes.
bool invert_homogeneous(const Simplex6& vertices, Eigen::Matrix<double, 7, 7>& inverse) {
  double a[7][14];
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) {
      a[r][c] = r == 0 ? 1.0 : vertices(r - 1, c);
      a[r][7 + c] = r == c ? 1.0 : 0.0;
    }
  }
  for (int c = 0; c < 7; ++c) {
    int pivot = c;
    for (int r = c + 1; r < 7; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    }
    if (!(std::abs(a[pivot][c]) > 0.0)) return false;
    if (pivot != c) {
      for (int k = 0; k < 14; ++k) std::swap(a[pivot][k], a[c][k]);
    }
    const double scale = 1.0 / a[c][c];
    for (int k = c; k < 14; ++k) a[c][k] *= scale;
    for (int r = 0; r < 7; ++r) {
      if (r == c) continue;
      const double factor = a[r][c];
      if (factor == 0.0) continue;
      for (int k = c; k < 14; ++k) a[r][k] -= factor * a[c][k];
    }
  }
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) inverse(r, c) = a[r][7 + c];
  }
  return true;
}

}  // namespace

SimplexFacets simplex_facets(const Simplex6& vertices) {
  SimplexFacets facets;
  if (!invert_homogeneous(vertices, facets.barycentric)) return facets;
  facets_from_barycentric(vertices, facets);
  return facets;
}

bool facet_planes_from_barycentric(SimplexFacets& facets) {
  // Barycentric coordinates lambda(x) = A^-1 [1; x]; facet k is lambda_k(x) = 0, and
  // lambda_k grows towards vertex k, so its outward normal is minus the gradient of lambda_k.
  facets.valid = false;
  const Eigen::Matrix<double, 7, 7>& inverse = facets.barycentric;
  for (int k = 0; k < 7; ++k) {
    const Wrench gradient = inverse.row(k).tail<6>().transpose();
    const double length = gradient.norm();
    if (!(length > 0.0) || !std::isfinite(length)) return false;
    const double reciprocal = 1.0 / length;
    facets.normals.col(k) = -reciprocal * gradient;
    facets.offsets(k) = reciprocal * inverse(k, 0);
  }
  return true;
}

void check_facet_planes(const Simplex6& vertices, SimplexFacets& facets) {
  double scale = 0.0;
  for (int j = 0; j < 7; ++j) scale = std::max(scale, vertices.col(j).norm());
  const double bound = kFacetResidual * (scale + 1.0);
  const Eigen::Matrix<double, 7, 7> heights = facets.normals.transpose() * vertices;
  for (int k = 0; k < 7; ++k) {
    for (int j = 0; j < 7; ++j) {
      if (j != k && !(std::abs(heights(k, j) - facets.offsets(k)) <= bound)) return;
    }
  }
  facets.valid = true;
}

void facets_from_barycentric(const Simplex6& vertices, SimplexFacets& facets) {
  if (facet_planes_from_barycentric(facets)) check_facet_planes(vertices, facets);
}

bool OriginContainment::append_column(const double* point) {
  // Column k of the QR of the differences corral_j - corral_0 (the point is corral_ column
  // size_ - 1), by classical Gram-Schmidt (the projections are independent, so they overlap),
  // run a second time when the first pass cancelled more than kReorthogonalize of the length
  // (Daniel-Gragg-Kaufman-Stewart: twice is enough, the basis stays orthogonal to rounding).
  const int k = size_ - 2;
  Wrench d = Eigen::Map<const Wrench>(point) - corral_.col(0);
  const double length = d.norm();
  double c[kDim];
  double r[kDim];  // column k of R above its diagonal: only R^-1 is kept
  for (int i = 0; i < k; ++i) c[i] = q_.col(i).dot(d);
  for (int i = 0; i < k; ++i) {
    d -= c[i] * q_.col(i);
    r[i] = c[i];
  }
  double residual = d.norm();
  if (residual < kReorthogonalize * length) {
    for (int i = 0; i < k; ++i) c[i] = q_.col(i).dot(d);
    for (int i = 0; i < k; ++i) {
      d -= c[i] * q_.col(i);
      r[i] += c[i];
    }
    residual = d.norm();
  }
  if (!(residual > kDependence * length) || !(residual > kDependence * scale_)) return false;
  const double reciprocal = 1.0 / residual;
  q_.col(k) = reciprocal * d;
  // The bordered inverse: R^-1 gains the column -R_old^-1 r_k / rho (rows independent, unlike
  // a back substitution) and 1 / rho. The base's coordinates gain q_k . c_0.
  for (int i = 0; i < k; ++i) {
    double sum = 0.0;
    for (int j = i; j < k; ++j) sum += r_inverse_(i, j) * r[j];
    r_inverse_(i, k) = -reciprocal * sum;
    r_inverse_(k, i) = 0.0;
  }
  r_inverse_(k, k) = reciprocal;
  base_coordinates_[static_cast<std::size_t>(k)] = q_.col(k).dot(corral_.col(0));
  return true;
}

bool OriginContainment::rebuild(const Eigen::Ref<const Wrenches>& points) {
  const int size = size_;
  for (int j = 0; j < size; ++j) corral_.col(j) = points.col(index_[static_cast<std::size_t>(j)]);
  // Points that were affinely independent stay so after deletions: this fails to rounding only.
  for (size_ = 2; size_ <= size; ++size_) {
    if (!append_column(corral_.col(size_ - 1).data())) return false;
  }
  size_ = size;
  return true;
}

bool OriginContainment::affine_minimizer(std::array<double, 7>& coefficients) const {
  // min |base + D beta|: with D = Q R, beta = -R^-1 Q^T base; the base keeps 1 - sum(beta).
  const int k = size_ - 1;
  double beta[kDim];
  for (int i = 0; i < k; ++i) {
    double sum = 0.0;
    for (int j = i; j < k; ++j)
      sum += r_inverse_(i, j) * base_coordinates_[static_cast<std::size_t>(j)];
    beta[i] = -sum;
  }
  double total = 0.0;
  for (int i = 0; i < k; ++i) {
    if (!std::isfinite(beta[i])) return false;
    coefficients[static_cast<std::size_t>(i) + 1] = beta[i];
    total += beta[i];
  }
  coefficients[0] = 1.0 - total;
  return true;
}

OriginContainment::Completion OriginContainment::complete_simplex(
    const Eigen::Ref<const Wrenches>& points) {
  // Greedily the point farthest from the corral's affine hull, until there are 7.
  const auto count = static_cast<int>(points.cols());
  while (size_ < kDim + 1) {
    const int k = size_ - 1;  // columns of q_
    int best = -1;
    double farthest = 0.0;
    for (int i = 0; i < count; ++i) {
      Wrench d = points.col(i) - corral_.col(0);
      for (int pass = 0; pass < 2; ++pass) {
        for (int j = 0; j < k; ++j) d -= q_.col(j).dot(d) * q_.col(j);
      }
      const double residual = d.norm();
      if (residual > farthest) {
        farthest = residual;
        best = i;
      }
    }
    if (!(farthest > kDependence * scale_)) return Completion::kFlat;
    corral_.col(size_) = points.col(best);
    index_[static_cast<std::size_t>(size_)] = best;
    ++size_;
    if (!append_column(corral_.col(size_ - 1).data())) return Completion::kFailed;
  }
  return Completion::kDone;
}

void OriginContainment::facets(SimplexFacets& facets) const {
  // With D = [c_1 - c_0 ... c_6 - c_0] = Q R, the weights of x on c_1..c_6 are
  // M (x - c_0) for M = R^-1 Q^T, and c_0 keeps 1 minus their sum.
  facets.valid = false;
  if (!found_simplex_) return;
  const Eigen::Matrix<double, 6, 6> m = r_inverse_ * q_.transpose();
  const Eigen::Matrix<double, 6, 1> at_base = m * corral_.col(0);
  Eigen::Matrix<double, 7, 7>& map = facets.barycentric;
  map.bottomRightCorner<6, 6>() = m;
  map.bottomLeftCorner<6, 1>() = -at_base;
  map.topRightCorner<1, 6>() = -m.colwise().sum();
  map(0, 0) = 1.0 + at_base.sum();
  facets_from_barycentric(corral_, facets);
}

ContainmentResult OriginContainment::test(const Eigen::Ref<const Wrenches>& points) {
  ContainmentResult result;
  found_simplex_ = false;
  const auto count = static_cast<int>(points.cols());
  if (count < kDim + 1) {
    result.verdict = Containment::kOutside;
    return result;
  }
  if (!points.allFinite()) return result;  // undecided
  double scale2 = 0.0;
  Wrench centroid = Wrench::Zero();
  for (int i = 0; i < count; ++i) {
    scale2 = std::max(scale2, points.col(i).squaredNorm());
    centroid += points.col(i);
  }
  if (scale2 == 0.0) {
    result.verdict = Containment::kOutside;
    return result;
  }
  scale_ = std::sqrt(scale2);

  // Start at the point farthest against the centroid: when the origin is outside, the centroid
  // itself usually separates, and the first major cycle sees it.
  int start = 0;
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    const double value = centroid.dot(points.col(i));
    if (value < lowest) {
      lowest = value;
      start = i;
    }
  }
  if (lowest > 0.0) {
    result.verdict = Containment::kOutside;
    return result;
  }

  // The origin in the corral's hull but the corral not full-dimensional, or the origin so near
  // the corral that rounding stalls Wolfe (x is a difference of O(1) points, so its direction is
  // noise once |x| ~ 1e-12): complete the simplex and let ExpandingPolytope decide.
  const auto near_simplex = [&]() {
    switch (complete_simplex(points)) {
      case Completion::kFailed:
        result.verdict = Containment::kUndecided;
        break;
      case Completion::kFlat:  // all points in a hyperplane: no interior at all
        result.verdict = Containment::kOutside;
        break;
      case Completion::kDone:
        result.verdict = Containment::kNearSimplexBoundary;
        result.simplex = index_;
        found_simplex_ = true;
        break;
    }
    return result;
  };
  const auto stalled = [&](const Wrench& x) {
    if (x.squaredNorm() <= kNearSimplexGap * kNearSimplexGap * scale2) return near_simplex();
    return result;  // undecided
  };

  size_ = 1;
  index_[0] = start;
  weight_[0] = 1.0;
  corral_.col(0) = points.col(start);
  Wrench x = corral_.col(0);
  std::array<double, 7> v{};
  int& steps = result.iterations;
  for (;;) {
    if (steps >= kMaxIterations) return stalled(x);
    ++steps;
    // Major cycle: the point farthest along -x.
    const double xx = x.squaredNorm();
    int best = 0;
    double value = std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) {
      const double dot = x.dot(points.col(i));
      if (dot < value) {
        value = dot;
        best = i;
      }
    }
    if (value > 0.0) {  // -x separates strictly
      result.verdict = Containment::kOutside;
      return result;
    }
    if (xx <= kContainmentGap * kContainmentGap * scale2) {
      // Common for wrenches: the edge wrenches of two contacts always span a hyperplane through
      // the origin (their subspaces share the force along the line joining the contacts).
      return near_simplex();
    }
    if (xx - value <= kContainmentGap * std::sqrt(xx) * scale_) {
      // x is the nearest point of the hull to within the gap: the origin is not strictly inside.
      result.verdict = Containment::kOutside;
      return result;
    }
    if (size_ == kDim + 1) return stalled(x);
    for (int j = 0; j < size_; ++j) {
      if (index_[static_cast<std::size_t>(j)] == best) return stalled(x);
    }
    corral_.col(size_) = points.col(best);
    index_[static_cast<std::size_t>(size_)] = best;
    weight_[static_cast<std::size_t>(size_)] = 0.0;
    ++size_;
    if (!append_column(corral_.col(size_ - 1).data())) {
      --size_;
      return stalled(x);
    }

    // Minor cycles: move to the affine minimizer of the corral, dropping points on the way.
    for (;;) {
      if (!affine_minimizer(v)) return result;
      bool interior = true;
      for (int j = 0; j < size_; ++j) interior = interior && v[static_cast<std::size_t>(j)] > 0.0;
      if (interior) {
        x.setZero();
        for (int j = 0; j < size_; ++j) {
          weight_[static_cast<std::size_t>(j)] = v[static_cast<std::size_t>(j)];
          x += v[static_cast<std::size_t>(j)] * corral_.col(j);
        }
        if (size_ == kDim + 1) {
          result.verdict = Containment::kInside;
          result.simplex = index_;
          found_simplex_ = true;
          return result;
        }
        break;
      }
      if (++steps >= kMaxIterations) return stalled(x);
      // Step from the current weights towards v until the first weight reaches zero.
      double theta = 1.0;
      int leaving = -1;
      for (int j = 0; j < size_; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        if (v[sj] <= 0.0) {
          const double t = weight_[sj] / (weight_[sj] - v[sj]);
          if (leaving < 0 || t < theta) {
            theta = t;
            leaving = j;
          }
        }
      }
      int kept = 0;
      x.setZero();
      for (int j = 0; j < size_; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        const double w = theta * v[sj] + (1.0 - theta) * weight_[sj];
        if (j == leaving || !(w > 0.0)) continue;
        index_[static_cast<std::size_t>(kept)] = index_[sj];
        weight_[static_cast<std::size_t>(kept)] = w;
        x += w * points.col(index_[sj]);
        ++kept;
      }
      if (kept == 0) return result;
      size_ = kept;
      if (!rebuild(points)) return result;
    }
  }
}

}  // namespace graspga
