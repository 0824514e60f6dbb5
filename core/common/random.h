#pragma once
/// @file
/// Seeded random source injected into every randomized algorithm of graspga.
///
/// Built on std::mt19937_64, whose output sequence the C++ standard fixes, and on
/// integer-only transforms of it (no std::*_distribution, whose results differ between
/// standard libraries), so the same seed gives the same run on every platform.

#include <cstddef>
#include <cstdint>
#include <random>

namespace graspga {

__extension__ typedef unsigned __int128 Uint128;  // GCC/Clang builtin; __extension__ for -Wpedantic

/// Deterministic pseudo-random source. Not thread-safe: give each thread its own.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Next raw 64-bit output of the engine.
  std::uint64_t next() { return engine_(); }

  /// Uniform integer in [0, n). @pre n > 0. Lemire's unbiased multiply-and-reject method.
  std::size_t uniform_index(std::size_t n) {
    const std::uint64_t range = n;
    Uint128 product = static_cast<Uint128>(next()) * range;
    auto low = static_cast<std::uint64_t>(product);
    if (low < range) {
      const std::uint64_t threshold = (0 - range) % range;
      while (low < threshold) {
        product = static_cast<Uint128>(next()) * range;
        low = static_cast<std::uint64_t>(product);
      }
    }
    return static_cast<std::size_t>(product >> 64);
  }

  /// Uniform integer in [lo, hi], both inclusive. @pre lo <= hi.
  int uniform_int(int lo, int hi) {
    return lo + static_cast<int>(uniform_index(static_cast<std::size_t>(hi - lo) + 1));
  }

  /// Uniform double in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// True with probability p (p <= 0 never, p >= 1 always).
  bool flip(double p) { return uniform01() < p; }

  /// The underlying engine, for algorithms that need a UniformRandomBitGenerator.
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace graspga

namespace graspga {

/// Derives an independent seed for a named sub-stream of a run (SplitMix64 of seed + stream),
/// so that e.g. surface sampling and the search draw unrelated numbers from one user seed.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Sub-stream numbers used with derive_seed().
inline constexpr std::uint64_t kSamplingStream = 1;
inline constexpr std::uint64_t kRobustStream = 2;  ///< The robust epsilon's contact moves.

}  // namespace graspga
