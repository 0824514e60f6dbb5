#pragma once
/// @file
/// A loop over [0, n) in chunks on several threads, for work whose result does not depend on
/// which thread did which chunk.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace graspga {

/// Calls work(begin, end) for consecutive chunks of `chunk` indices covering [0, n), taken in
/// turn by `threads` threads (this one among them; at least one), and returns when all are done.
template <class Index, class Work>
void parallel_chunks(Index n, Index chunk, int threads, const Work& work) {
  std::atomic<Index> next{0};
  const auto run = [&] {
    for (;;) {
      const Index begin = next.fetch_add(chunk);
      if (begin >= n) return;
      work(begin, std::min(n, begin + chunk));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (std::thread& thread : pool) thread.join();
}

}  // namespace graspga
