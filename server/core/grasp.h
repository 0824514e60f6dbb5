#pragma once
/// @file
/// A grasp: one index into a PointSet per finger, for a hand of 3, 4 or 5 fingers.

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <initializer_list>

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

  friend bool operator==(const Grasp& a, const Grasp& b) {
    return a.size_ == b.size_ && std::equal(a.begin(), a.end(), b.begin());
  }
  friend bool operator!=(const Grasp& a, const Grasp& b) { return !(a == b); }
  /// Lexicographic on the indices, a shorter grasp first when one is a prefix of the other.
  friend bool operator<(const Grasp& a, const Grasp& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  std::array<value_type, kMaxFingers> indices_{};
  std::uint8_t size_;
};

}  // namespace graspga
