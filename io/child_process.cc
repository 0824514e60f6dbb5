#include "io/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <new>
#include <stdexcept>

namespace graspga {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// The child's answer on the pipe: a tag, the payload's length (8 bytes, host order), the payload.
constexpr char kResultTag = 'R';
constexpr char kRefusalTag = 'E';
constexpr char kOutOfMemoryTag = 'M';
constexpr std::size_t kHeaderBytes = 1 + sizeof(std::uint64_t);

// The caller's address space now (VmSize), in bytes; 0 if unknown.
std::size_t current_address_space() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  if (!(statm >> pages)) return 0;
  return pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

void write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return;  // the caller has gone; nothing to tell
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
}

void answer(int fd, char tag, const std::string& payload) {
  char header[kHeaderBytes];
  header[0] = tag;
  const std::uint64_t length = payload.size();
  std::memcpy(header + 1, &length, sizeof(length));
  write_all(fd, header, sizeof(header));
  write_all(fd, payload.data(), payload.size());
}

[[noreturn]] void run_child(int fd, const std::function<std::string()>& work,
                            const ChildLimits& limits, std::size_t address_space_limit) {
  // A crash must end the child with its signal, whatever handlers the caller installed
  // (sanitizers, libFuzzer, Python), so that the caller can name it.
  for (const int signal_number : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGXCPU}) {
    ::signal(signal_number, SIG_DFL);
  }
  const rlimit cpu{static_cast<rlim_t>(limits.cpu_seconds),
                   static_cast<rlim_t>(limits.cpu_seconds) + 1};
  ::setrlimit(RLIMIT_CPU, &cpu);
  if (address_space_limit > 0) {
    const rlimit memory{address_space_limit, address_space_limit};
    ::setrlimit(RLIMIT_AS, &memory);
  }
  try {
    answer(fd, kResultTag, work());
  } catch (const std::invalid_argument& refusal) {
    answer(fd, kRefusalTag, refusal.what());
  } catch (const std::bad_alloc&) {
    answer(fd, kOutOfMemoryTag, "");
  } catch (const std::exception& error) {
    answer(fd, kRefusalTag, error.what());
  }
  ::_exit(0);
}

std::string signal_name(int signal_number) {
  switch (signal_number) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGABRT:
      return "SIGABRT";
    case SIGKILL:
      return "SIGKILL";
    case SIGXCPU:
      return "SIGXCPU";
    default:
      return "signal " + std::to_string(signal_number);
  }
}

}  // namespace

bool child_memory_limit_applies() { return !kSanitized; }

std::string run_in_child_process(const std::function<std::string()>& work,
                                 const ChildLimits& limits, const std::string& what) {
  std::size_t address_space_limit = 0;
  if (!kSanitized && limits.extra_address_space_bytes > 0) {
    address_space_limit = current_address_space() + limits.extra_address_space_bytes;
  }
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(what + ": cannot make a pipe for its reader: " + std::strerror(errno));
  }
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(what + ": cannot start its reader process: " + std::strerror(error));
  }
  if (child == 0) {
    ::close(fds[0]);
    run_child(fds[1], work, limits, address_space_limit);
  }
  ::close(fds[1]);

  // Read until the child closes its end; kill it if it outlives twice its CPU time (it may
  // block rather than spin).
  std::string received;
  bool timed_out = false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(2 * limits.cpu_seconds + 1);
  char buffer[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      ::kill(child, SIGKILL);
      break;
    }
    pollfd readable{fds[0], POLLIN, 0};
    const int ready = ::poll(&readable, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) continue;
    const ssize_t got = ::read(fds[0], buffer, sizeof(buffer));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    received.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }

  const std::string cpu_message =
      what + ": reading it took more than " + std::to_string(limits.cpu_seconds) + " CPU seconds";
  if (timed_out) {
    throw std::invalid_argument(what + ": reading it did not end within " +
                                std::to_string(2 * limits.cpu_seconds + 1) + " s");
  }
  if (WIFSIGNALED(status)) {
    const int signal_number = WTERMSIG(status);
    if (signal_number == SIGXCPU) throw std::invalid_argument(cpu_message);
    throw std::invalid_argument(what + ": its reader crashed (" + signal_name(signal_number) +
                                "); the file is malformed");
  }
  std::uint64_t length = 0;
  if (received.size() >= kHeaderBytes) std::memcpy(&length, received.data() + 1, sizeof(length));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || received.size() < kHeaderBytes ||
      received.size() - kHeaderBytes != length) {
    throw std::invalid_argument(what + ": its reader ended without an answer (exit status " +
                                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                "); the file is malformed");
  }
  std::string payload = received.substr(kHeaderBytes);
  switch (received[0]) {
    case kResultTag:
      return payload;
    case kOutOfMemoryTag:
      if (address_space_limit == 0)
        throw std::invalid_argument(what + ": reading it ran out of memory");
      throw std::invalid_argument(what + ": reading it needs more than " +
                                  std::to_string(limits.extra_address_space_bytes >> 20) +
                                  " MB of memory");
    default:
      throw std::invalid_argument(payload);
  }
}

}  // namespace graspga
