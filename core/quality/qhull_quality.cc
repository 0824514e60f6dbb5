#include "core/quality/qhull_quality.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace graspga {

struct QhullQuality::Context {
  qhT qh;
  std::vector<coordT> points;  // Qhull's input copy; Qhull may touch it, the caller's stays const.
  std::vector<char> options;   // qh_new_qhull wants a mutable C string.
  std::vector<char> triangulated;  // options + " Qt", for volumes
  FILE* discard = nullptr;         // Qhull's error stream: diagnostics are not ours to print.
};

QhullQuality::QhullQuality() : context_(std::make_unique<Context>()) {
  context_->discard = std::fopen("/dev/null", "w");
  const std::string options = kOptions;
  context_->options.assign(options.begin(), options.end());
  context_->options.push_back('\0');
  const std::string triangulated = options + " Qt";
  context_->triangulated.assign(triangulated.begin(), triangulated.end());
  context_->triangulated.push_back('\0');
}

QhullQuality::~QhullQuality() {
  if (context_->discard != nullptr) std::fclose(context_->discard);
}

template <typename Read, typename Value>
Value QhullQuality::with_hull(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points,
    std::vector<char>& options, Value degenerate, Read read) {
  constexpr int kDim = 6;
  const auto count = static_cast<int>(points.cols());
  if (count < kDim + 1) return degenerate;
  Context& c = *context_;
  c.points.resize(static_cast<std::size_t>(kDim) * static_cast<std::size_t>(count));
  Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>>(c.points.data(), kDim, count) = points;

  qhT* qh = &c.qh;
  FILE* errors = c.discard != nullptr ? c.discard : stderr;
  qh_zero(qh, errors);
  const int exit_code =
      qh_new_qhull(qh, kDim, count, c.points.data(), False, options.data(), nullptr, errors);
  Value value = exit_code != 0 ? degenerate : read(qh);
  qh_freeqhull(qh, !qh_ALL);
  int long_bytes = 0;
  int total_long_bytes = 0;
  qh_memfreeshort(qh, &long_bytes, &total_long_bytes);
  return value;
}

HullQuality QhullQuality::evaluate(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches) {
  HullQuality degenerate;
  degenerate.degenerate = true;
  return with_hull(wrenches, context_->options, degenerate, [](qhT* qh) {
    // Facet hyperplanes are normal . x + offset = 0 with outward unit normals, so the origin is
    // inside every half-space exactly when every offset is negative; its distance is -offset.
    HullQuality result;
    double nearest = std::numeric_limits<double>::infinity();
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
         facet = facet->next) {
      ++result.facets;
      nearest = std::min(nearest, -facet->offset);
    }
    result.epsilon = nearest > kForceClosureTolerance ? nearest : 0.0;
    return result;
  });
}

double QhullQuality::volume(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points) {
  return with_hull(points, context_->triangulated, 0.0, [](qhT* qh) {
    constexpr double kSixFactorial = 720.0;
    double total = 0.0;
    Eigen::Matrix<double, 6, 6> simplex;
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
         facet = facet->next) {
      int column = 0;
      vertexT* vertex = nullptr;
      vertexT** vertexp = nullptr;
      FOREACHvertex_(facet->vertices) {
        if (column < 6)
          simplex.col(column) = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(vertex->point);
        ++column;
      }
      if (column != 6) continue;  // "Qt" makes every facet a simplex; never taken
      const double cone = std::abs(simplex.determinant()) / kSixFactorial;
      total += facet->offset < 0.0 ? cone : -cone;
    }
    return total;
  });
}

double QhullQuality::qhull_volume(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points) {
  return with_hull(points, context_->options, 0.0, [](qhT* qh) {
    qh_getarea(qh, qh->facet_list);
    return static_cast<double>(qh->totvol);
  });
}

}  // namespace graspga
