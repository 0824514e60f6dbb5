#include "core/common/threads.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "core/common/parallel_chunks.h"

namespace graspga {
namespace {

TEST(ThreadsTest, ZeroMeansEveryCoreAndAPositiveCountIsKept) {
  const unsigned cores = std::thread::hardware_concurrency();
  EXPECT_EQ(resolve_threads(0), cores == 0 ? 1 : static_cast<int>(cores));
  EXPECT_EQ(resolve_threads(3), 3);
  EXPECT_EQ(resolve_threads(1), 1);
}

// Every index of [0, n) is visited exactly once, whatever the chunk and thread counts.
TEST(ParallelChunksTest, CoversEveryIndexOnce) {
  for (const std::int64_t n : {0, 1, 7, 64, 1001}) {
    for (const std::int64_t chunk : {1, 3, 64, 5000}) {
      for (const int threads : {1, 2, 5}) {
        std::vector<std::atomic<int>> visits(static_cast<std::size_t>(n));
        parallel_chunks<std::int64_t>(n, chunk, threads, [&](std::int64_t begin, std::int64_t end) {
          ASSERT_LE(end - begin, chunk);
          for (std::int64_t i = begin; i < end; ++i) ++visits[static_cast<std::size_t>(i)];
        });
        for (std::int64_t i = 0; i < n; ++i) {
          ASSERT_EQ(visits[static_cast<std::size_t>(i)].load(), 1)
              << "n " << n << " chunk " << chunk << " threads " << threads << " index " << i;
        }
      }
    }
  }
}

}  // namespace
}  // namespace graspga
