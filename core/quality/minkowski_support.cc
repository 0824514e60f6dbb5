#include "core/quality/minkowski_support.h"

namespace graspga {

double MinkowskiSupport::support(const Wrench& direction, Wrench& point, std::int64_t& id) const {
  point.setZero();
  id = 0;
  double total = 0.0;
  const auto contacts = static_cast<int>(primitive_.cols() / m_);
  for (int c = 0; c < contacts; ++c) {
    int best = -1;
    double value = 0.0;  // the zero wrench, kept on ties
    for (int j = 0; j < m_; ++j) {
      const double dot = direction.dot(primitive_.col(c * m_ + j));
      if (dot > value) {
        value = dot;
        best = j;
      }
    }
    id = id * (m_ + 1) + best + 1;  // contact 0 is the most significant digit
    if (best >= 0) {
      point += primitive_.col(c * m_ + best);
      total += value;
    }
  }
  return total;
}

std::int64_t MinkowskiSupport::id_of_primitive(int column) const {
  std::int64_t place = 1;
  const auto contacts = static_cast<int>(primitive_.cols() / m_);
  for (int c = column / m_; c < contacts - 1; ++c) place *= m_ + 1;
  return (column % m_ + 1) * place;
}

}  // namespace graspga
