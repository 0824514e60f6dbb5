#include "io/child_process.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kWhat = "mesh file 'x.obj'";

TEST(ChildProcess, ReturnsTheBytesOfTheWork) {
  EXPECT_EQ(run_in_child_process([] { return std::string("triangles"); }, {}, kWhat), "triangles");
  EXPECT_EQ(run_in_child_process([] { return std::string(); }, {}, kWhat), "");
}

TEST(ChildProcess, CarriesAnswersLargerThanAPipe) {
  std::string big(5'000'000, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7919);
  EXPECT_EQ(run_in_child_process([&big] { return big; }, {}, kWhat), big);
}

TEST(ChildProcess, RunsTheWorkInAnotherProcess) {
  const pid_t caller = ::getpid();
  const std::string child =
      run_in_child_process([] { return std::to_string(::getpid()); }, {}, kWhat);
  EXPECT_NE(child, std::to_string(caller));
  int touched = 0;
  run_in_child_process(
      [&touched] {
        touched = 1;
        return std::string();
      },
      {}, kWhat);
  EXPECT_EQ(touched, 0);  // the child's memory is its own
}

TEST(ChildProcess, PassesTheWorksRefusalOn) {
  EXPECT_THAT(
      [] {
        run_in_child_process(
            []() -> std::string { throw std::invalid_argument("mesh file 'x.obj' has no faces"); },
            {}, kWhat);
      },
      ThrowsMessage<std::invalid_argument>("mesh file 'x.obj' has no faces"));
}

TEST(ChildProcess, NamesTheSignalOfACrash) {
  EXPECT_THAT(
      [] {
        run_in_child_process(
            []() -> std::string {
              std::raise(SIGSEGV);
              return "unreached";
            },
            {}, kWhat);
      },
      ThrowsMessage<std::invalid_argument>(
          "mesh file 'x.obj': its reader crashed (SIGSEGV); the file is malformed"));
  EXPECT_THAT(
      [] {
        run_in_child_process(
            []() -> std::string {
              std::abort();
              return "unreached";
            },
            {}, kWhat);
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("its reader crashed (SIGABRT)")));
}

TEST(ChildProcess, RefusesAnExitWithoutAnAnswer) {
  EXPECT_THAT(
      [] {
        run_in_child_process(
            []() -> std::string {
              ::_exit(3);
              return "unreached";
            },
            {}, kWhat);
      },
      ThrowsMessage<std::invalid_argument>(
          "mesh file 'x.obj': its reader ended without an answer (exit status 3); the file is "
          "malformed"));
}

// The message of running `work` with a 1 s CPU limit.
std::string message_within_one_cpu_second(const std::function<std::string()>& work) {
  ChildLimits limits;
  limits.cpu_seconds = 1;
  try {
    run_in_child_process(work, limits, kWhat);
  } catch (const std::invalid_argument& refusal) {
    return refusal.what();
  }
  return "no refusal";
}

TEST(ChildProcess, StopsASpinningReaderAtItsCpuLimit) {
  EXPECT_EQ(message_within_one_cpu_second([]() -> std::string {
              volatile unsigned long spins = 0;
              for (;;) spins = spins + 1;
            }),
            "mesh file 'x.obj': reading it took more than 1 CPU seconds");
}

TEST(ChildProcess, KillsABlockedReaderAfterTwiceItsCpuLimit) {
  EXPECT_EQ(message_within_one_cpu_second([]() -> std::string {
              for (;;) ::pause();
            }),
            "mesh file 'x.obj': reading it did not end within 3 s");
}

TEST(ChildProcess, BoundsTheMemoryTheReaderAdds) {
  if (!child_memory_limit_applies())
    GTEST_SKIP() << "sanitizer builds reserve shadow memory; no bound is applied";
  ChildLimits limits;
  limits.extra_address_space_bytes = std::size_t{64} << 20;
  EXPECT_THAT(
      [&limits] {
        run_in_child_process(
            []() -> std::string {
              std::vector<char> huge(std::size_t{1} << 30, 'x');
              return std::string(1, huge[12345]);
            },
            limits, kWhat);
      },
      ThrowsMessage<std::invalid_argument>(
          "mesh file 'x.obj': reading it needs more than 64 MB of memory"));
  // Below the bound the same work is fine.
  EXPECT_EQ(run_in_child_process(
                [] {
                  std::vector<char> small(std::size_t{16} << 20, 'y');
                  return std::string(1, small[12345]);
                },
                limits, kWhat),
            "y");
}

}  // namespace
}  // namespace graspga
