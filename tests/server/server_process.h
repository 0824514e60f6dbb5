#pragma once
// A real graspga-server process for the DDS tests and benchmarks: spawned with its own domain id,
// its log in a file, terminated or killed on demand and always reaped.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace graspga::testing {

class ServerProcess {
 public:
  /// Starts `binary` (default: the build's graspga-server) on `domain`; its log goes to a file
  /// in `log_dir` (default: the system temp dir).
  ServerProcess(int domain, std::vector<std::string> extra_args = {},
                const std::string& binary = GRASPGA_SERVER_BIN,
                const std::string& log_dir = "/tmp") {
    static int started = 0;  // several servers may share a domain
    log_path_ = log_dir + "/graspga_server_" + std::to_string(domain) + "_" +
                std::to_string(::getpid()) + "_" + std::to_string(started++) + ".log";
    std::vector<std::string> args{binary, "--domain", std::to_string(domain)};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, 2, 1);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error("cannot start " + args[0]);
    }
    posix_spawn_file_actions_destroy(&actions);
  }

  ~ServerProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  pid_t pid() const { return pid_; }

  /// Sends a signal (SIGTERM, SIGKILL, ...).
  void signal(int number) { ::kill(pid_, number); }

  /// Waits for the process to end; returns its exit code, or 128 + signal, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

  /// Everything the server logged so far.
  std::string log() const {
    std::ifstream in(log_path_);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  /// Waits until the log holds `text`; returns whether it does.
  bool wait_log(const std::string& text, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (log().find(text) == std::string::npos) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }

 private:
  pid_t pid_ = -1;
  std::string log_path_;
};

}  // namespace graspga::testing
