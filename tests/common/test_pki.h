#pragma once
// A DDS-Security test PKI for the tests: made once per test binary, at test time, by
// scripts/security/make-test-pki.sh in a scratch directory (nothing secret is in the tree).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "run_command.h"

namespace graspga::testing {

/// The directory holding the security directories `server`, `client` and `monitor` (and the
/// test CA in `ca`), removed when the binary exits.
inline const std::string& test_pki() {
  static const std::string dir = [] {
    const std::string out =
        ::testing::TempDir() + "/graspga_test_pki_" + std::to_string(::getpid());
    std::filesystem::remove_all(out);
    const CommandOutcome made =
        run_command(std::string(GRASPGA_SOURCE_DIR) + "/scripts/security/make-test-pki.sh " + out);
    if (made.exit_code != 0) throw std::runtime_error("make-test-pki.sh failed: " + made.output);
    static const std::string removed_at_exit = out;
    std::atexit([] { std::filesystem::remove_all(removed_at_exit); });
    return out;
  }();
  return dir;
}

/// The security directory of one role of the test PKI: "server", "client" or "monitor".
inline std::string security_dir(const std::string& role) { return test_pki() + "/" + role; }

}  // namespace graspga::testing
