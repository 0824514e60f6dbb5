// Runs the real graspga-optimum binary: its command line and its record. The cross-check with
// the Qhull reference is graspga_optimum_agreement_test.cc.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/optimum_options.h"
#include "tests/common/run_command.h"

namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

graspga::testing::CommandOutcome run_optimum(const std::string& arguments) {
  return graspga::testing::run_command(std::string(GRASPGA_OPTIMUM_BIN) + " " + arguments, "&1");
}

nlohmann::json optimum_json(const std::string& arguments, const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + ".json";
  const auto outcome = run_optimum(arguments + " -q --json " + path);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(GraspgaOptimumTest, TakesTheObjectAndContactFieldsOnly) {
  const graspga::OptimumOptions o = graspga::parse_optimum_options(
      {"--object", "torus", "--points", "80", "--cone-edges", "4", "--half-angle", "20", "--metric",
       "linf", "--fingers", "3", "--threads", "2", "--top-k", "5", "--no-distribution"});
  EXPECT_EQ(o.object, "torus");
  EXPECT_EQ(o.parameters.points, 80);
  EXPECT_EQ(o.parameters.contact_model.cone_edges, 4);
  EXPECT_EQ(o.parameters.contact_model.friction_half_angle_deg, 20.0);
  EXPECT_EQ(o.parameters.contact_model.metric, graspga::QualityMetric::kLinf);
  EXPECT_EQ(o.parameters.search.fingers, 3);
  EXPECT_EQ(o.parameters.search.threads, 2);
  EXPECT_EQ(o.top_k, 5);
  EXPECT_FALSE(o.distribution);
  EXPECT_THAT(
      [] {
        graspga::parse_optimum_options({"--population", "30"});
      },
      ThrowsMessage<graspga::UsageError>("unknown argument '--population' (see --help)"));
  EXPECT_THAT(
      [] {
        graspga::parse_optimum_options({"--top-k", "0"});
      },
      ThrowsMessage<graspga::UsageError>("--top-k: 0 is outside [1, 100000]"));
  EXPECT_THAT(
      [] {
        graspga::parse_optimum_options({"--fingers", "6"});
      },
      ThrowsMessage<graspga::UsageError>("--fingers: 6 is outside [3, 5]"));
}

TEST(GraspgaOptimumTest, ReportsTheOptimumCountAndQuantiles) {
  const auto outcome = run_optimum("--object ellipsoid42 --points 40 --cone-edges 4");
  ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
  EXPECT_THAT(outcome.output, HasSubstr("91390 grasps, "));
  EXPECT_THAT(outcome.output, HasSubstr("optimum epsilon "));
  EXPECT_THAT(outcome.output, HasSubstr("epsilon quantiles of the force-closure grasps:  p0 "));
  EXPECT_THAT(outcome.output, HasSubstr("100%  91390 of 91390 grasps"));  // progress, not a tty
  const nlohmann::json run =
      optimum_json("--object ellipsoid42 --points 40 --cone-edges 4 --top-k 7", "ellipsoid");
  EXPECT_EQ(run["schema"], "graspga.optimum/1");
  EXPECT_EQ(run["grasps"], 91390);
  EXPECT_EQ(run["object"]["points"], 40);
  EXPECT_EQ(run["best"].size(), 7u);
  EXPECT_EQ(run["best"][0]["epsilon"], run["optimum"]);
  EXPECT_EQ(run["quantiles"]["1"], run["optimum"]);
  EXPECT_EQ(run["evaluated"], run["force_closure"]);
  // The same flags as graspga-offline's sample the same points: the same seed, the same object.
  EXPECT_EQ(run["sampling_seed"], 1);
  EXPECT_EQ(run_optimum("--population 3").exit_code, 2);
}

}  // namespace

namespace {

nlohmann::json committed_record(const std::string& name) {
  std::ifstream in(std::string(GRASPGA_SOURCE_DIR) + "/docs/optimality/" + name + ".json");
  EXPECT_TRUE(in.good()) << name;
  return nlohmann::json::parse(in);
}

}  // namespace

// The certifying pass gives the committed exhaustive optimum of every 200-point record (the
// 400-point ones: docs/optimality.md, "Certify", and bench/certify_report.py).
TEST(GraspgaOptimumTest, CertifyGivesTheCommittedOptimumOfEvery200PointRecord) {
  for (const char* object : {"duck", "ellipsoid42", "torus"}) {
    for (const int m : {4, 8}) {
      const std::string name = std::string(object) + "-200-m" + std::to_string(m);
      const nlohmann::json want = committed_record(name);
      const nlohmann::json got = optimum_json(std::string("--certify --object ") + object +
                                                  " --points 200 --cone-edges " + std::to_string(m),
                                              "certify-" + name);
      EXPECT_EQ(got["schema"], "graspga.certify/1");
      EXPECT_TRUE(got["certified"].get<bool>()) << name;
      EXPECT_EQ(got["optimum"].get<double>(), want["optimum"].get<double>()) << name;
      EXPECT_EQ(got["best"]["indices"], want["best"][0]["indices"]) << name;
      EXPECT_EQ(got["grasps"], want["grasps"]);
      EXPECT_EQ(got["closed_share"].get<double>(), 1.0);
      EXPECT_LT(got["candidates"].get<double>(), 0.01 * want["grasps"].get<double>()) << name;
    }
  }
}

TEST(GraspgaOptimumTest, CertifyHonoursConstraintsAndTheTimeLimitOthersRefuseThem) {
  const nlohmann::json spanned = optimum_json(
      "--certify --object torus --points 80 --cone-edges 4 --max-span 0.5", "certify-span");
  EXPECT_TRUE(spanned["certified"].get<bool>());
  EXPECT_EQ(spanned["best"]["indices"].size(), 4u);
  EXPECT_THAT(
      [] {
        graspga::parse_optimum_options({"--max-span", "0.5"});
      },
      ThrowsMessage<graspga::UsageError>(
          "hand constraints need --certify: the exhaustive pass evaluates every grasp"));
  EXPECT_THAT(
      [] {
        graspga::parse_optimum_options({"--time-limit", "5"});
      },
      ThrowsMessage<graspga::UsageError>(
          "--time-limit needs --certify: the exhaustive pass runs to the end"));
  const auto outcome = run_optimum("--certify --object torus --points 80 --cone-edges 4");
  ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
  EXPECT_THAT(outcome.output, HasSubstr("certified optimum epsilon "));
  EXPECT_THAT(outcome.output, HasSubstr("closed 100.00%"));
}
