#pragma once
/// @file
/// A grasp: one index into a PointSet per finger, for a hand of 3, 4 or 5 fingers.

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "core/common/random.h"

namespace graspga {

/// Fingers a grasp may have. The paper's hand, and the default, has 4.
inline constexpr int kMinFingers = 3;
inline constexpr int kMaxFingers = 5;
inline constexpr int kDefaultFingers = 4;

/// D indices into a PointSet, one contact per finger (D in [kMinFingers, kMaxFingers]). A value
/// type without allocation: searches hold millions. Default-constructed it is the paper's
/// 4-finger grasp {0, 0, 0, 0}; Grasp::zeros(D) makes one of D fingers.
class Grasp {
 public:
  using value_type = std::int32_t;
  using iterator = value_type*;
  using const_iterator = const value_type*;

  Grasp() : size_(kDefaultFingers) {}
  /// The indices in their order, e.g. Grasp{3, 1, 2, 0}. Needs 1 to kMaxFingers of them.
  Grasp(std::initializer_list<value_type> indices)
      : size_(static_cast<std::uint8_t>(indices.size())) {
    assert(indices.size() >= 1 && indices.size() <= static_cast<std::size_t>(kMaxFingers));
    std::copy(indices.begin(), indices.end(), indices_.begin());
  }
  /// A grasp of `fingers` indices, all 0 (1 <= fingers <= kMaxFingers).
  static Grasp zeros(int fingers) {
    assert(fingers >= 1 && fingers <= kMaxFingers);
    Grasp grasp;
    grasp.size_ = static_cast<std::uint8_t>(fingers);
    return grasp;
  }

  std::size_t size() const { return size_; }
  /// The number of fingers, as an int.
  int fingers() const { return size_; }
  value_type& operator[](std::size_t i) { return indices_[i]; }
  value_type operator[](std::size_t i) const { return indices_[i]; }
  iterator begin() { return indices_.data(); }
  iterator end() { return indices_.data() + size_; }
  const_iterator begin() const { return indices_.data(); }
  const_iterator end() const { return indices_.data() + size_; }

  /// The same indices in ascending order.
  Grasp sorted() const {
    Grasp out = *this;
    switch (size_) {  // a fixed length lets the compiler unroll: searches sort every grasp
      case 3:
        sort_first<3>(out.indices_);
        break;
      case 4:
        sort_first<4>(out.indices_);
        break;
      case 5:
        sort_first<5>(out.indices_);
        break;
      default:
        std::sort(out.begin(), out.end());
    }
    return out;
  }
  /// Whether two indices are equal (such a chromosome is not a D-finger grasp).
  bool repeats_an_index() const {
    switch (size_) {
      case 3:
        return repeats_in_first<3>(indices_);
      case 4:
        return repeats_in_first<4>(indices_);
      case 5:
        return repeats_in_first<5>(indices_);
      default:
        for (std::size_t i = 0; i < size_; ++i) {
          for (std::size_t j = i + 1; j < size_; ++j) {
            if (indices_[i] == indices_[j]) return true;
          }
        }
        return false;
    }
  }
  /// All kMaxFingers slots, the unused ones 0 (so hashing and comparing need no length).
  const std::array<value_type, kMaxFingers>& slots() const { return indices_; }

  friend bool operator==(const Grasp& a, const Grasp& b) {
    return a.size_ == b.size_ && a.indices_ == b.indices_;  // unused slots are always 0
  }
  friend bool operator!=(const Grasp& a, const Grasp& b) { return !(a == b); }
  /// Lexicographic on the indices, a shorter grasp first when one is a prefix of the other.
  friend bool operator<(const Grasp& a, const Grasp& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  using Slots = std::array<value_type, kMaxFingers>;

  template <std::size_t D>
  static void sort_first(Slots& a) {  // insertion sort of a[0, D)
    for (std::size_t i = 1; i < D; ++i) {
      const value_type v = a[i];
      std::size_t j = i;
      for (; j > 0 && a[j - 1] > v; --j) a[j] = a[j - 1];
      a[j] = v;
    }
  }
  template <std::size_t D>
  static bool repeats_in_first(const Slots& a) {
    bool repeated = false;
    for (std::size_t i = 0; i < D; ++i) {
      for (std::size_t j = i + 1; j < D; ++j) repeated |= a[i] == a[j];
    }
    return repeated;
  }

  Slots indices_{};  // beyond size_: 0
  std::uint8_t size_;
};

/// `fingers` distinct uniform indices in [0, num_points). @pre num_points >= fingers.
inline Grasp random_distinct_grasp(int fingers, std::ptrdiff_t num_points, Random& rng) {
  Grasp grasp = Grasp::zeros(fingers);
  const auto n = static_cast<std::size_t>(num_points);
  for (std::size_t i = 0; i < grasp.size(); ++i) {
    std::int32_t candidate;
    do {
      candidate = static_cast<std::int32_t>(rng.uniform_index(n));
    } while (std::find(grasp.begin(), grasp.begin() + static_cast<std::ptrdiff_t>(i), candidate) !=
             grasp.begin() + static_cast<std::ptrdiff_t>(i));
    grasp[i] = candidate;
  }
  return grasp;
}

}  // namespace graspga
