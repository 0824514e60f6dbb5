// Runs the real graspga-offline binary as a user would and checks its outputs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/common/run_command.h"

namespace {

using ::testing::HasSubstr;

using Outcome = graspga::testing::CommandOutcome;

/// Runs graspga-offline; its stderr joins the captured stdout unless `stderr_to` names a file.
Outcome run_offline(const std::string& arguments, const std::string& stderr_to = "&1") {
  return graspga::testing::run_command(std::string(GRASPGA_OFFLINE_BIN) + " " + arguments,
                                       stderr_to);
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(GraspgaOfflineTest, WritesTheRunSchema) {
  const std::string json = temp_path("offline_run.json");
  const Outcome o = run_offline(
      "--object ellipsoid42 --points 300 --population 30 "
      "--generations 8 --seed 5 --top-k 7 --json " +
      json);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("gen    8/8"));
  EXPECT_THAT(o.output, HasSubstr("unique force-closure grasps"));
  const nlohmann::json run = read_json(json);
  EXPECT_EQ(run["schema"], "graspga.run/1");
  EXPECT_EQ(run["object"]["name"], "ellipsoid42");
  EXPECT_EQ(run["object"]["num_points"], 300);
  EXPECT_EQ(run["object"]["centroid"].size(), 3u);
  EXPECT_GT(run["object"]["torque_scale"].get<double>(), 0.0);
  EXPECT_EQ(run["contact_model"]["friction_half_angle_deg"], 10.0);
  EXPECT_EQ(run["contact_model"]["cone_edges"], 8);
  EXPECT_EQ(run["contact_model"]["metric"], "L1");
  EXPECT_EQ(run["search"]["method"], "ga");
  EXPECT_EQ(run["search"]["seed"], 5);
  EXPECT_EQ(run["search"]["population"], 30);
  EXPECT_EQ(run["search"]["generations"], 8);
  EXPECT_EQ(run["search"]["crossover_probability"], 0.9);
  EXPECT_EQ(run["search"]["mutation_probability"], 0.48);
  EXPECT_EQ(run["search"]["mutation_scheme"], "galib");
  EXPECT_EQ(run["evaluations"], 30 * 9);
  ASSERT_EQ(run["generations"].size(), 9u);
  const auto& last = run["generations"].back();
  EXPECT_EQ(last["generation"], 8);
  EXPECT_EQ(last["evaluations"], 270);
  EXPECT_EQ(last["unique_force_closure"], run["unique_force_closure"]);
  EXPECT_EQ(last["best_grasp"].size(), 4u);
  EXPECT_GT(run["unique_force_closure"].get<int>(), 0);
  ASSERT_GT(run["grasps"].size(), 0u);
  EXPECT_LE(run["grasps"].size(), 7u);
  double previous = 1e300;
  for (const auto& grasp : run["grasps"]) {
    EXPECT_EQ(grasp["indices"].size(), 4u);
    EXPECT_EQ(grasp["contacts"].size(), 4u);
    EXPECT_EQ(grasp["normals"].size(), 4u);
    EXPECT_LE(grasp["epsilon"].get<double>(), previous);
    previous = grasp["epsilon"].get<double>();
  }
  EXPECT_EQ(run["grasps"][0]["epsilon"], last["best_epsilon"]);
}

TEST(GraspgaOfflineTest, SameSeedSameRunAndPointsExport) {
  const std::string a = temp_path("seed_a.json"), b = temp_path("seed_b.json");
  const std::string ply = temp_path("points.ply");
  const std::string common = "--object torus --points 200 --population 20 --generations 5 -q ";
  ASSERT_EQ(run_offline(common + "--method random --seed 3 --json " + a + " --points-out " + ply)
                .exit_code,
            0);
  ASSERT_EQ(run_offline(common + "--method random --seed 3 --json " + b).exit_code, 0);
  nlohmann::json ja = read_json(a), jb = read_json(b);
  ja.erase("elapsed_s");
  jb.erase("elapsed_s");
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(ja["search"]["method"], "random");
  std::ifstream points(ply, std::ios::binary);
  std::string magic;
  std::getline(points, magic);
  EXPECT_EQ(magic, "ply");
}

TEST(GraspgaOfflineTest, JsonToStandardOutputIsParseable) {
  const Outcome o = run_offline(
      "--object ellipsoid42 --points 100 --population 10 "
      "--generations 2 -q --json -",
      "/dev/null");
  ASSERT_EQ(o.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(o.output)["schema"], "graspga.run/1");
}

TEST(GraspgaOfflineTest, RecordsTheMutationScheme) {
  const Outcome o = run_offline(
      "--object ellipsoid42 --points 100 --population 10 --generations 2 -q "
      "--mutation-scheme gene --json -",
      "/dev/null");
  ASSERT_EQ(o.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(o.output)["search"]["mutation_scheme"], "gene");
}

TEST(GraspgaOfflineTest, BadArgumentsExitWithUsageStatusNamingTheArgument) {
  Outcome o = run_offline("--points zero");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("graspga-offline: --points: expected an integer, got 'zero'"));
  o = run_offline("--bogus 1");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.output, HasSubstr("unknown argument '--bogus'"));
}

TEST(GraspgaOfflineTest, BadObjectsExitWithAnInputError) {
  Outcome o = run_offline("--object /nonexistent/mesh.obj");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("/nonexistent/mesh.obj"));
  o = run_offline("--object teapot");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("unknown object 'teapot'"));
  o = run_offline("--object ellipsoid42 --json /nonexistent/dir/run.json -q --generations 1");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("cannot open '/nonexistent/dir/run.json' for writing"));
}

TEST(GraspgaOfflineTest, HelpListsTheOptions) {
  const Outcome o = run_offline("--help");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_THAT(o.output, HasSubstr("--metric L1|Linf"));
}

}  // namespace
