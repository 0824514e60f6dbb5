#include "core/qhull_quality.h"

#include <algorithm>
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
  FILE* discard = nullptr;     // Qhull's error stream: diagnostics are not ours to print.
};

QhullQuality::QhullQuality() : context_(std::make_unique<Context>()) {
  context_->discard = std::fopen("/dev/null", "w");
  const std::string options = kOptions;
  context_->options.assign(options.begin(), options.end());
  context_->options.push_back('\0');
}

QhullQuality::~QhullQuality() {
  if (context_->discard != nullptr) std::fclose(context_->discard);
}

HullQuality QhullQuality::evaluate(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches) {
  constexpr int kDim = 6;
  HullQuality result;
  const auto count = static_cast<int>(wrenches.cols());
  if (count < kDim + 1) {
    result.degenerate = true;
    return result;
  }
  Context& c = *context_;
  c.points.resize(static_cast<std::size_t>(kDim) * static_cast<std::size_t>(count));
  Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>>(c.points.data(), kDim, count) = wrenches;

  qhT* qh = &c.qh;
  FILE* errors = c.discard != nullptr ? c.discard : stderr;
  qh_zero(qh, errors);
  const int exit_code =
      qh_new_qhull(qh, kDim, count, c.points.data(), False, c.options.data(), nullptr, errors);
  if (exit_code != 0) {
    result.degenerate = true;
  } else {
    // Facet hyperplanes are normal . x + offset = 0 with outward unit normals, so the origin is
    // inside every half-space exactly when every offset is negative; its distance is -offset.
    double nearest = std::numeric_limits<double>::infinity();
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
         facet = facet->next) {
      ++result.facets;
      nearest = std::min(nearest, -facet->offset);
    }
    result.epsilon = nearest > kForceClosureTolerance ? nearest : 0.0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_bytes = 0;
  int total_long_bytes = 0;
  qh_memfreeshort(qh, &long_bytes, &total_long_bytes);
  return result;
}

}  // namespace graspga
