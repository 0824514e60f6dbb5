#pragma once
// Runs a shell command as a user would and captures what it prints, for tests of the programs.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace graspga::testing {

struct CommandOutcome {
  int exit_code = -1;  ///< -1 if the command did not exit normally.
  std::string output;  ///< Standard output, plus standard error unless redirected.
};

/// Runs `command` through the shell; its stderr joins the captured stdout unless `stderr_to`
/// names a file.
inline CommandOutcome run_command(const std::string& command, const std::string& stderr_to = "&1") {
  CommandOutcome outcome;
  FILE* pipe = popen((command + " 2>" + stderr_to).c_str(), "r");
  if (pipe == nullptr) return outcome;
  std::array<char, 4096> buffer;
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    outcome.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

}  // namespace graspga::testing
