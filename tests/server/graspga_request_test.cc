// graspga-request and graspga-server as a user runs them: exit codes and messages.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server_process.h"
#include "tests/common/run_command.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

using Outcome = testing::CommandOutcome;

Outcome run(const std::string& command) { return testing::run_command(command); }

const std::string kRequest = GRASPGA_REQUEST_BIN;

TEST(GraspgaRequestTest, NoServerIsAClearMessageAndExitCodeNotAHang) {
  const auto start = std::chrono::steady_clock::now();
  const Outcome o =
      run(kRequest + " --domain 120 --server-timeout 1 --object ellipsoid42 --points 100");
  EXPECT_EQ(o.exit_code, 3);
  EXPECT_THAT(
      o.output,
      HasSubstr("no graspga server for action 'graspga/plan_grasps' on domain 120 within 1.0 s"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 8s);
}

TEST(GraspgaRequestTest, RunsAGoalWritesTheRecordAndReportsRejections) {
  testing::ServerProcess server(121);
  const std::string json = ::testing::TempDir() + "/request_run.json";
  Outcome o = run(kRequest +
                  " --domain 121 --object torus --points 300 --population 20 "
                  "--generations 4 --seed 2 --json " +
                  json);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("gen    4/4"));
  std::ifstream in(json);
  const auto record = nlohmann::json::parse(in);
  EXPECT_EQ(record["schema"], "graspga.run/1");
  EXPECT_EQ(record["object"]["name"], "torus");
  EXPECT_EQ(record["evaluations"], 100);
  EXPECT_EQ(record["generations"].size(), 5u);

  o = run(kRequest +
          " --domain 121 --object torus --points 300 --half-angle 89.5 --cone-edges 3 "
          "--population 2 --generations 1 --mutation 0.5 --action-name graspga/plan_grasps "
          "--feedback-every 1 --top-k 1");
  EXPECT_EQ(o.exit_code, 0) << o.output;  // unusual but valid

  o = run(kRequest +
          " --domain 121 --object torus --points 300 --generations 2 --no-normals "
          "--time-limit 100 -q");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("normals from the server (not sent)"));
}

TEST(GraspgaRequestTest, RejectedGoalExitsFourWithTheReason) {
  testing::ServerProcess server(122, {"--max-points", "100"});
  const Outcome o = run(kRequest + " --domain 122 --object torus --points 300 --generations 2");
  EXPECT_EQ(o.exit_code, 4);
  EXPECT_THAT(o.output, HasSubstr("goal rejected: object 'torus': has 300 points, more than the "
                                  "server's limit of 100 (--max-points)"));
}

TEST(GraspgaRequestTest, BadCommandLinesExitTwo) {
  Outcome o = run(kRequest + " --domain 999");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("--domain: domain id '999' is not an integer in [0, 232]"));
  o = run(kRequest + " --server-timeout soon");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("--server-timeout: expected a number, got 'soon'"));
  o = run(std::string(GRASPGA_SERVER_BIN) + " --workers 0");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("graspga-server: --workers: 0 is outside [1, 1024]"));
  o = run(std::string(GRASPGA_SERVER_BIN) + " --bogus 1");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("unknown argument '--bogus'"));
  o = run(std::string(GRASPGA_SERVER_BIN) + " --domain 123 --profile /nonexistent.xml");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("Fast DDS profile '/nonexistent.xml' does not exist"));
}

}  // namespace
}  // namespace graspga
