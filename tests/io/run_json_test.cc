#include "io/run_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

RunRecord sample_record() {
  RunRecord record;
  record.object_name = "duck";
  record.object_source = "builtin:duck";
  record.num_points = 300;
  record.frame.centroid = {0.1, 1.0 / 3.0, -2e-17};
  record.frame.torque_scale = 0.7071067811865476;
  record.parameters.search.population = 20;
  record.parameters.search.seed = 12345678901234ULL;
  record.evaluations = 2100;
  record.unique_force_closure = 17;
  record.final_population_force_closure = 3;
  record.stopped = true;
  record.elapsed_s = 0.125;
  GenerationReport report;
  report.generation = 1;
  report.evaluations = 40;
  report.best_epsilon = 0.0123456789012345;
  report.mean_fitness = 1e-300;
  report.unique_force_closure = 2;
  report.best_grasp = {1, 2, 3, 299};
  record.generations = {report, report};
  record.generations[1].generation = 2;
  GraspRecord grasp;
  grasp.indices = {4, 5, 6, 7};
  for (std::size_t i = 0; i < 4; ++i) {
    grasp.contacts.emplace_back(0.1 * i, -1.0 / 7.0 + 0.01 * i * i, 3.0);
    grasp.normals.emplace_back(0, 0, -1);
  }
  grasp.pose = grasp_pose(grasp.contacts, grasp.normals);
  grasp.epsilon = 0.0123456789012345;
  record.grasps = {grasp};
  return record;
}

std::string text_of(const RunRecord& record) { return run_to_json(record).dump(2); }

TEST(RunJsonTest, ReadsBackWhatItWritesBitForBit) {
  const RunRecord record = sample_record();
  const RunRecord read = run_from_json(text_of(record), "run");
  EXPECT_EQ(run_to_json(read), run_to_json(record));
  EXPECT_EQ(read.frame.centroid, record.frame.centroid);
  EXPECT_EQ(read.grasps[0].contacts[1], record.grasps[0].contacts[1]);
  EXPECT_EQ(read.parameters.search.seed, 12345678901234ULL);
}

RunRecord record_with_hand() {
  RunRecord record = sample_record();
  HandConfiguration hand;
  hand.hand = "allegro4";
  hand.palm.position = {0.25, -1.0 / 3.0, 1e-9};
  hand.palm.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  hand.joint_names = {"a", "b"};
  hand.joint_positions = {0.1, 1.0 / 7.0};
  hand.pre_grasp_positions = {0.05, -0.25};
  hand.fingers = {"thumb", "index", "middle", "ring"};
  for (int i = 0; i < 4; ++i) hand.tip_centres.emplace_back(i, 1.0 / (i + 3.0), -i);
  hand.tip_distances = {1e-13, 2e-13, 0.0, 4e-7};
  hand.clearance = -2.5e-4;
  record.grasps[0].hand = hand;
  record.hand_fits = HandFitCounts{"allegro4", 90, 1};
  record.object_scale = 0.0316;
  record.parameters.hand_name = "allegro4";
  return record;
}

TEST(RunJsonTest, ReadsBackAHandBitForBitAndNamesItsProblems) {
  const RunRecord record = record_with_hand();
  const RunRecord read = run_from_json(text_of(record), "run");
  EXPECT_EQ(run_to_json(read), run_to_json(record));
  ASSERT_TRUE(read.grasps[0].hand && read.hand_fits);
  EXPECT_EQ(read.grasps[0].hand->joint_positions[1], 1.0 / 7.0);
  EXPECT_EQ(read.hand_fits->tried, 90);
  EXPECT_EQ(read.object_scale, 0.0316);
  // Without object points the clearance is unknown: null, read back as such.
  RunRecord unknown = record;
  unknown.grasps[0].hand->clearance = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(run_to_json(unknown)["grasps"][0]["hand"]["clearance"].is_null());
  EXPECT_EQ(run_to_json(run_from_json(text_of(unknown), "run")), run_to_json(unknown));
  nlohmann::json run = run_to_json(record);
  run["grasps"][0]["hand"]["fingers"].erase(3);
  EXPECT_THAT([&] { run_from_json(run.dump(), "run"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("run: grasps[0].hand.fingers: expected 4 elements, got 3")));
  run = run_to_json(record);
  run["grasps"][0]["hand"]["joint_positions"].push_back(1.0);
  EXPECT_THAT([&] { run_from_json(run.dump(), "run"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("run: grasps[0].hand.joint_positions: expected 2 elements, got 3")));
  run = run_to_json(record);
  run["hand_fits"]["tried"] = -1;
  EXPECT_THAT(
      [&] { run_from_json(run.dump(), "run"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("run: hand_fits.tried: -1 is outside")));
}

TEST(RunJsonTest, ReadsBackThreeFingersConstraintsFrameAndPose) {
  RunRecord record = sample_record();
  PlanParameters& p = record.parameters;
  p.search.fingers = 3;
  p.hand.max_span = 0.25;
  p.hand.excluded_halfspaces.push_back({Eigen::Vector3d(0, 0, -1), -0.02});
  p.hand.excluded_boxes.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3)});
  p.hand.approach = ApproachCone{Eigen::Vector3d(0, 0, -1), 45};
  p.frame_id = "table/part_7";
  p.unit = LengthUnit::kMillimetre;
  for (auto& g : record.generations) g.best_grasp = {1, 2, 3};
  GraspRecord& grasp = record.grasps[0];
  grasp.indices = {4, 5, 7};
  grasp.contacts.pop_back();
  grasp.normals.pop_back();
  grasp.pose = grasp_pose(grasp.contacts, grasp.normals);
  const std::string text = text_of(record);
  const RunRecord read = run_from_json(text, "run");
  EXPECT_EQ(run_to_json(read), run_to_json(record));
  EXPECT_EQ(read.parameters.hand.excluded_boxes[0].max, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(read.parameters.frame_id, "table/part_7");
  const nlohmann::json json = nlohmann::json::parse(text);
  EXPECT_EQ(json["hand"]["exclude_halfspace"], nlohmann::json::parse("[[0.0, 0.0, -1.0, -0.02]]"));
  EXPECT_EQ(json["frame"]["unit"], "mm");
  EXPECT_EQ(json["grasps"][0]["pose"]["orientation"].size(), 4u);
  // A grasp of 4 indices in a 3-finger record is named.
  nlohmann::json wrong = json;
  wrong["grasps"][0]["indices"].push_back(9);
  EXPECT_THAT([&] { run_from_json(wrong.dump(), "run"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("grasps[0].indices: expected 3 elements, got 4")));
  wrong = json;
  wrong["hand"]["exclude_box"][0][3] = -1;
  EXPECT_THAT(
      [&] { run_from_json(wrong.dump(), "run"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("hand.exclude_box: x0 = 0 is above x1 = -1")));
}

TEST(RunJsonTest, IgnoresUnknownMembersAndDefaultsAbsentOrNullFields) {
  nlohmann::json run = run_to_json(sample_record());
  run["added_later"] = {1, 2, 3};
  run["object"]["colour"] = "yellow";
  run["search"]["mutation_scheme"] = nullptr;  // runs recorded before the field existed
  run["search"].erase("population");
  const RunRecord read = run_from_json(run.dump(), "run");
  EXPECT_EQ(read.parameters.search.population, PlanParameters{}.search.population);
  EXPECT_EQ(run_to_json(read)["search"]["mutation_scheme"],
            run_to_json(RunRecord{})["search"]["mutation_scheme"]);
}

TEST(RunJsonTest, NamesThePathOfEveryProblem) {
  const auto expect_error = [](const nlohmann::json& run, const std::string& message) {
    EXPECT_THAT([&] { run_from_json(run.dump(), "run file 'r.json'"); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("run file 'r.json': " + message)))
        << run.dump();
  };
  const nlohmann::json good = run_to_json(sample_record());
  nlohmann::json run = good;
  run["schema"] = "graspga.run/2";
  expect_error(run, "schema: 'graspga.run/2' is not graspga.run/1");
  run = good;
  run.erase("generations");
  expect_error(run, "generations: missing");
  run = good;
  run["grasps"][0]["contacts"][2] = {1, 2};
  expect_error(run, "grasps[0].contacts[2]: expected 3 elements, got 2");
  run = good;
  run["grasps"][0]["indices"][3] = 300;
  expect_error(run, "grasps[0].indices[3]: 300 is outside [0, 299]");
  run = good;
  run["generations"][1]["best_grasp"][0] = -1;
  expect_error(run, "generations[1].best_grasp[0]: -1 is outside [0, 299]");
  run = good;
  run["generations"][0]["best_epsilon"] = "high";
  expect_error(run, "generations[0].best_epsilon: expected a number, got string \"high\"");
  run = good;
  run["object"]["num_points"] = 3;
  expect_error(run, "object.num_points: 3 is outside [4, 2147483647]");
  run = good;
  run["search"]["population"] = 1;
  expect_error(run, "search.population: 1 is outside [2, 1000000]");
  run = good;
  run["contact_model"]["metric"] = "L7";
  expect_error(run, "contact_model.metric: ");
  run = good;
  run["stopped"] = 1;
  expect_error(run, "stopped: expected true or false, got number 1");
  expect_error(nlohmann::json::array(), "the record: expected an object, got array []");
  EXPECT_THAT([] { run_from_json("{\"schema\": ", "run"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("run: not JSON: ")));
  EXPECT_THAT([] { run_from_json("{\"elapsed_s\": 1e999}", "run"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("run: not JSON: ")));
}

}  // namespace
}  // namespace graspga
