#include "core/search/local_optima.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/common/random.h"

namespace graspga {
namespace {

using ::testing::ElementsAre;
using ::testing::Field;

ArchivedGrasp optimum(int first, double epsilon) {
  return {Grasp{first, first + 1, first + 2, first + 3}, epsilon};
}

auto indices_start(int first) {
  return Field(&ArchivedGrasp::indices, Grasp{first, first + 1, first + 2, first + 3});
}

TEST(LocalOptimaTest, KeepsTheBestDistinctOptimaBestFirst) {
  LocalOptima optima(3, 4);
  EXPECT_TRUE(optima.add(optimum(0, 0.2), nullptr));
  EXPECT_TRUE(optima.add(optimum(10, 0.5), nullptr));
  EXPECT_FALSE(optima.add(optimum(10, 0.5), nullptr));  // found before: not twice
  EXPECT_TRUE(optima.add(optimum(20, 0.1), nullptr));
  EXPECT_TRUE(optima.add(optimum(30, 0.3), nullptr));   // pushes the worst out
  EXPECT_TRUE(optima.add(optimum(40, 0.05), nullptr));  // below the elite: found, not kept
  EXPECT_THAT(optima.elite(), ElementsAre(indices_start(10), indices_start(30), indices_start(0)));
  EXPECT_EQ(optima.found(), 5u);
}

TEST(LocalOptimaTest, RetiresAnOptimumWhoseKicksKeepReturningToKnownOptima) {
  LocalOptima optima(8, 3);
  optima.add(optimum(0, 0.5), nullptr);
  optima.add(optimum(10, 0.4), nullptr);
  const Grasp best = optimum(0, 0.5).indices;
  optima.add(optimum(0, 0.5), &best);   // back to itself: 1
  optima.add(optimum(10, 0.4), &best);  // to another known optimum: 2
  EXPECT_THAT(optima.elite(), ElementsAre(indices_start(0), indices_start(10)));
  optima.add(optimum(0, 0.5), &best);  // 3: retired
  EXPECT_THAT(optima.elite(), ElementsAre(indices_start(10)));
  // Retired for good: finding it again does not bring it back.
  EXPECT_FALSE(optima.add(optimum(0, 0.5), nullptr));
  EXPECT_THAT(optima.elite(), ElementsAre(indices_start(10)));
}

TEST(LocalOptimaTest, AKickThatFindsANewOptimumIsNoReturn) {
  LocalOptima optima(8, 1);
  optima.add(optimum(0, 0.5), nullptr);
  const Grasp best = optimum(0, 0.5).indices;
  EXPECT_TRUE(optima.add(optimum(10, 0.6), &best));
  EXPECT_THAT(optima.elite(), ElementsAre(indices_start(10), indices_start(0)));
  // A return counted against an optimum no longer in the elite changes nothing.
  const Grasp gone = optimum(50, 0.1).indices;
  EXPECT_FALSE(optima.add(optimum(10, 0.6), &gone));
  EXPECT_EQ(optima.elite().size(), 2u);
}

TEST(LocalOptimaTest, PropertyTheEliteIsSortedDistinctAndWithinCapacity) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Random rng(seed);
    LocalOptima optima(5, 2);
    for (int step = 0; step < 200; ++step) {
      const int first = static_cast<int>(rng.uniform_index(30)) * 4;
      const ArchivedGrasp found = optimum(first, 0.01 * (1 + first % 17));
      const auto& elite = optima.elite();
      const Grasp kicked = elite.empty() ? Grasp{} : elite[rng.uniform_index(elite.size())].indices;
      optima.add(found, elite.empty() ? nullptr : &kicked);
      ASSERT_LE(optima.elite().size(), 5u) << "seed " << seed;
      for (std::size_t i = 1; i < optima.elite().size(); ++i) {
        ASSERT_GE(optima.elite()[i - 1].epsilon, optima.elite()[i].epsilon) << "seed " << seed;
        ASSERT_NE(optima.elite()[i - 1].indices, optima.elite()[i].indices) << "seed " << seed;
      }
    }
    EXPECT_LE(optima.found(), 30u);
  }
}

TEST(LocalOptimaTest, RefusesAnEmptyEliteOrTabu) {
  EXPECT_THAT([] { LocalOptima(0, 4); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::StrEq("local optima: the elite needs room for one")));
  EXPECT_THAT([] { LocalOptima(8, 0); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::StrEq("local optima: tabu_returns must be at least 1")));
}

}  // namespace
}  // namespace graspga
