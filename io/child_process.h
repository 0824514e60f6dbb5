#pragma once
/// @file
/// Runs a reader that graspga does not own (assimp) in a child process, so that a file which
/// crashes it, spins it or makes it allocate without end becomes an error message instead of
/// the end of the calling process.

#include <cstddef>
#include <functional>
#include <string>

namespace graspga {

/// What the child may use.
struct ChildLimits {
  /// CPU seconds; the kernel stops the child (SIGXCPU, then SIGKILL) past them, and the caller
  /// kills it once twice as many wall-clock seconds have passed.
  int cpu_seconds = 10;
  /// Address space the child may add to what it shares with the caller, in bytes (0: no
  /// bound). Not applied in sanitizer builds, whose shadow memory is reserved address space.
  std::size_t extra_address_space_bytes = 0;
};

/// Whether ChildLimits::extra_address_space_bytes is applied in this build (not under a
/// sanitizer).
bool child_memory_limit_applies();

/// Runs `work` in a child made with fork() and returns the bytes it returned.
/// The child writes them through a pipe and ends with _exit(), so nothing of the caller's
/// (open files, DDS participants, atexit handlers) runs twice. Only the calling thread exists in
/// the child: `work` must not wait on other threads or take locks they may hold.
/// @param work  the reading; it throws std::invalid_argument to refuse its input.
/// @param limits  the child's CPU time and memory.
/// @param what  names the input in messages, e.g. "mesh file 'a.obj'".
/// @throws std::invalid_argument with work's own message if work threw it; with
///         "<what>: its reader crashed (SIGSEGV)" and similar if the child died of a signal or
///         exited without an answer; with "<what>: reading it took more than N CPU seconds"
///         past the CPU limit, "<what>: reading it did not end within N s" past twice that
///         in wall-clock time; with "<what>: reading it needs more than N MB" on std::bad_alloc.
/// @throws std::runtime_error if no child process could be started.
std::string run_in_child_process(const std::function<std::string()>& work,
                                 const ChildLimits& limits, const std::string& what);

}  // namespace graspga
