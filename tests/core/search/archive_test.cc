#include "core/search/archive.h"

#include <gtest/gtest.h>

namespace graspga {
namespace {

TEST(ForceClosureArchiveTest, KeysGraspsByTheirUnorderedIndexSet) {
  ForceClosureArchive archive;
  EXPECT_TRUE(archive.add({3, 1, 2, 0}, 0.5));
  EXPECT_FALSE(archive.add({0, 1, 2, 3}, 0.5));
  EXPECT_FALSE(archive.add({2, 3, 0, 1}, 0.5));
  EXPECT_EQ(archive.size(), 1u);
  EXPECT_TRUE(archive.contains({1, 0, 3, 2}));
  EXPECT_EQ(archive.best(5).front().indices, (Grasp{0, 1, 2, 3}));
}

TEST(ForceClosureArchiveTest, NeverStoresGraspsThatAreNotForceClosure) {
  ForceClosureArchive archive;
  EXPECT_FALSE(archive.add({0, 1, 2, 3}, 0.0));
  EXPECT_FALSE(archive.add({0, 1, 2, 4}, -1.0));
  EXPECT_EQ(archive.size(), 0u);
  EXPECT_TRUE(archive.best(10).empty());
}

TEST(ForceClosureArchiveTest, BestIsOrderedByEpsilonThenIndices) {
  ForceClosureArchive archive;
  archive.add({9, 8, 7, 6}, 0.1);
  archive.add({1, 2, 3, 4}, 0.3);
  archive.add({5, 2, 3, 4}, 0.3);
  archive.add({0, 2, 3, 4}, 0.2);
  const auto best = archive.best(3);
  ASSERT_EQ(best.size(), 3u);
  EXPECT_EQ(best[0].indices, (Grasp{1, 2, 3, 4}));
  EXPECT_EQ(best[1].indices, (Grasp{2, 3, 4, 5}));
  EXPECT_EQ(best[2].epsilon, 0.2);
  EXPECT_EQ(archive.best(100).size(), 4u);
}

}  // namespace
}  // namespace graspga
