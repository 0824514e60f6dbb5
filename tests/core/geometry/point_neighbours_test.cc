#include "core/geometry/point_neighbours.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include "core/common/random.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// The k nearest by brute force, nearest first, ties by the lower index.
std::vector<std::int32_t> brute_force(const Eigen::Matrix3Xd& p, Eigen::Index i, int k) {
  std::vector<std::pair<double, std::int32_t>> all;
  for (Eigen::Index j = 0; j < p.cols(); ++j) {
    if (j != i) all.emplace_back((p.col(j) - p.col(i)).squaredNorm(), static_cast<std::int32_t>(j));
  }
  std::sort(all.begin(), all.end());
  std::vector<std::int32_t> out;
  for (int j = 0; j < k; ++j) out.push_back(all[static_cast<std::size_t>(j)].second);
  return out;
}

// The lazy table and all_nearest_neighbours (cell by cell, on 1 and 3 threads) both give the
// brute-force lists.
void expect_matches_brute_force(const Eigen::Matrix3Xd& positions, int k) {
  NeighbourTable table(positions, k);
  ASSERT_EQ(table.size(), positions.cols());
  const NeighbourRows one_thread = all_nearest_neighbours(positions, k, 1);
  ASSERT_EQ(all_nearest_neighbours(positions, k, 3), one_thread);
  ASSERT_EQ(one_thread.size(), static_cast<std::size_t>(positions.cols() * table.k()));
  for (Eigen::Index i = 0; i < positions.cols(); ++i) {
    const auto expected = brute_force(positions, i, table.k());
    for (int j = 0; j < table.k(); ++j) {
      ASSERT_EQ(table.neighbour(i, j), expected[static_cast<std::size_t>(j)])
          << "point " << i << " neighbour " << j;
      ASSERT_EQ(one_thread[static_cast<std::size_t>(i * table.k() + j)],
                expected[static_cast<std::size_t>(j)])
          << "all_nearest_neighbours: point " << i << " neighbour " << j;
    }
  }
}

TEST(NeighbourTableTest, MatchesBruteForceOnSurfaceSamples) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    expect_matches_brute_force(testing::ellipsoid_points(700, 0.06, 0.04, 0.03, seed).positions,
                               12);
  }
  // Far from the origin (map coordinates): the cells' rounding must not lose a neighbour.
  const Eigen::Matrix3Xd shifted =
      testing::ellipsoid_points(700, 0.06, 0.04, 0.03, 7).positions.colwise() +
      Eigen::Vector3d(5e5, 4e6, 300.0);
  expect_matches_brute_force(shifted, 18);
  // More neighbours than the cells around a point hold: all_nearest_neighbours falls back on
  // the query that grows ring by ring.
  expect_matches_brute_force(testing::ellipsoid_points(700, 0.06, 0.04, 0.03, 6).positions, 90);
}

TEST(NeighbourTableTest, MatchesBruteForceOnUniformCubeAndLine) {
  Random rng(9);
  Eigen::Matrix3Xd cube(3, 500), line = Eigen::Matrix3Xd::Zero(3, 300);
  for (Eigen::Index i = 0; i < cube.cols(); ++i) {
    cube.col(i) << rng.uniform01(), rng.uniform01(), rng.uniform01();
  }
  for (Eigen::Index i = 0; i < line.cols(); ++i) line(0, i) = rng.uniform01();  // flat box
  expect_matches_brute_force(cube, 7);
  expect_matches_brute_force(line, 5);
}

TEST(NeighbourTableTest, MatchesBruteForceOnADenseSurfaceQueriedInAnyOrder) {
  // 20,000 surface points: the grid shrinks to the surface's density; query a seeded subset,
  // each list computed on first use, and ask again for the same answer.
  const Eigen::Matrix3Xd p = testing::ellipsoid_points(20000, 0.06, 0.04, 0.03, 17).positions;
  NeighbourTable table(p, 12);
  Random rng(18);
  for (int q = 0; q < 200; ++q) {
    const auto i = static_cast<Eigen::Index>(rng.uniform_index(20000));
    const auto expected = brute_force(p, i, 12);
    for (int j = 0; j < 12; ++j) ASSERT_EQ(table.neighbour(i, j), expected[j]) << i;
    EXPECT_EQ(table.neighbour(i, 0), expected[0]);
  }
}

TEST(NeighbourTableTest, FindsNeighboursInAFarClusterAndForIsolatedPoints) {
  // Two tight clusters a million cell widths apart: k = 5 needs the other cluster.
  Eigen::Matrix3Xd p(3, 6);
  p << 0, 1e-9, 2e-9, 1, 1 + 1e-9, 1 + 2e-9,  //
      0, 0, 0, 0, 0, 0,                       //
      0, 0, 0, 0, 0, 0;
  expect_matches_brute_force(p, 5);
  Random rng(19);
  Eigen::Matrix3Xd sparse(3, 300);  // a dense blob plus a few far outliers
  for (Eigen::Index i = 0; i < sparse.cols(); ++i) {
    const double spread = i % 50 == 0 ? 100.0 : 0.01;
    sparse.col(i) << spread * rng.uniform01(), spread * rng.uniform01(), spread * rng.uniform01();
  }
  expect_matches_brute_force(sparse, 8);
}

TEST(NeighbourTableTest, BreaksTiesByIndexOnAGrid) {
  Eigen::Matrix3Xd grid(3, 64);
  for (int i = 0; i < 64; ++i) grid.col(i) << i % 4, (i / 4) % 4, i / 16;
  expect_matches_brute_force(grid, 6);
}

TEST(NeighbourTableTest, ClampsKAndHandlesCoincidentPoints) {
  const Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 5);
  NeighbourTable table(same, 12);
  EXPECT_EQ(table.k(), 4);
  for (Eigen::Index i = 0; i < 5; ++i) {
    std::set<std::int32_t> seen;
    for (int j = 0; j < 4; ++j) seen.insert(table.neighbour(i, j));
    EXPECT_EQ(seen.size(), 4u);
    EXPECT_EQ(seen.count(static_cast<std::int32_t>(i)), 0u);
  }
}

TEST(NeighbourTableTest, RejectsBadInputsByName) {
  EXPECT_THAT([] { NeighbourTable(Eigen::Matrix3Xd::Zero(3, 1), 3); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("neighbour table needs at least 2 points, got 1")));
  EXPECT_THAT([] { NeighbourTable(Eigen::Matrix3Xd::Zero(3, 4), 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("neighbour count 0 is below 1")));
  Eigen::Matrix3Xd bad = Eigen::Matrix3Xd::Zero(3, 4);
  bad(1, 2) = std::nan("");
  EXPECT_THAT([&] { NeighbourTable(bad, 2); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("neighbour table: a point has a non-finite coordinate")));
}

}  // namespace
}  // namespace graspga
