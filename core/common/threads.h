#pragma once
/// @file
/// How many threads a parallel step uses.

namespace graspga {

/// `threads`, or every core for 0 (at least 1).
int resolve_threads(int threads);

}  // namespace graspga
