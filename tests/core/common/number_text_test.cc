#include "core/common/number_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

namespace graspga {
namespace {

TEST(NumberTextTest, IntegralValuesHaveNoExponentNorPoint) {
  EXPECT_EQ(shortest_text(10.0), "10");
  EXPECT_EQ(shortest_text(0.0), "0");
  EXPECT_EQ(shortest_text(-3.0), "-3");
  EXPECT_EQ(shortest_text(1e14), "100000000000000");
}

TEST(NumberTextTest, ShortestDecimalThatReadsBack) {
  EXPECT_EQ(shortest_text(0.1), "0.1");
  EXPECT_EQ(shortest_text(0.9), "0.9");
  EXPECT_EQ(shortest_text(0.48), "0.48");
  EXPECT_EQ(shortest_text(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(shortest_text(1e-12), "1e-12");
  EXPECT_EQ(shortest_text(1e300), "1e+300");
}

// Property: for any finite double, the text reads back as the same double, bit for bit.
TEST(NumberTextTest, EveryFiniteDoubleReadsBackExactly) {
  std::mt19937_64 rng(20261222);
  std::uniform_int_distribution<std::uint64_t> bits;
  int checked = 0;
  while (checked < 20000) {
    const std::uint64_t word = bits(rng);
    double value;
    static_assert(sizeof value == sizeof word);
    std::memcpy(&value, &word, sizeof value);
    if (!std::isfinite(value)) continue;
    const std::string text = shortest_text(value);
    ASSERT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    ++checked;
  }
  EXPECT_EQ(shortest_text(std::numeric_limits<double>::denorm_min()), "5e-324");
}

}  // namespace
}  // namespace graspga
