#include "core/common/threads.h"

#include <algorithm>
#include <thread>

namespace graspga {

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace graspga
