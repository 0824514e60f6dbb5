// The exhaustive pass of graspga-optimum with the fast evaluator against the same pass with
// the Qhull reference (label agreement: minutes of Qhull, so not among the unit tests).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/search/exhaustive_search.h"
#include "tests/common/run_command.h"

namespace {

nlohmann::json optimum_json(const std::string& arguments, const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + ".json";
  const auto outcome = graspga::testing::run_command(
      std::string(GRASPGA_OPTIMUM_BIN) + " " + arguments + " -q --json " + path, "&1");
  EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// Grasps of the top list grouped by epsilon: consecutive ranks closer than `tie` are one group
// (symmetric objects have grasps whose epsilons differ only by rounding, which the two
// evaluators may order either way). The last group may be cut by the list's length.
std::vector<std::set<std::vector<int>>> tie_groups(const nlohmann::json& best, double tie) {
  std::vector<std::set<std::vector<int>>> groups;
  double previous = INFINITY;
  for (const auto& grasp : best) {
    const double epsilon = grasp["epsilon"].get<double>();
    if (groups.empty() || previous - epsilon >= tie) groups.emplace_back();
    groups.back().insert(grasp["indices"].get<std::vector<int>>());
    previous = epsilon;
  }
  return groups;
}

// The cross-check: every grasp of an object's points evaluated exhaustively with the fast
// evaluator and with the Qhull reference, both ways: the duck at 60 points (487,635 grasps,
// about 2 minutes of Qhull on 2 cores), the symmetric ellipsoid and torus at 30. The count,
// the top 100 (up to ties within 1e-12) and the quantiles agree.
TEST(GraspgaOptimumTest, FastAndQhullPassesAgree) {
  for (const auto& [object, points] :
       std::vector<std::pair<std::string, int>>{{"duck", 60}, {"ellipsoid42", 30}, {"torus", 30}}) {
    const std::string common = "--object " + object + " --points " + std::to_string(points) +
                               " --cone-edges 4 --top-k 100";
    const nlohmann::json fast = optimum_json(common + " --evaluator fast", object + "-fast");
    const nlohmann::json qhull = optimum_json(common + " --evaluator qhull", object + "-qhull");
    EXPECT_EQ(fast["grasps"], graspga::binomial(points, 4)) << object;
    EXPECT_EQ(fast["force_closure"], qhull["force_closure"]) << object;
    EXPECT_GT(fast["force_closure"].get<long>(), 100) << object;
    EXPECT_NEAR(fast["optimum"].get<double>(), qhull["optimum"].get<double>(), 1e-13) << object;
    ASSERT_EQ(fast["best"].size(), qhull["best"].size()) << object;
    for (std::size_t r = 0; r < fast["best"].size(); ++r) {
      EXPECT_NEAR(fast["best"][r]["epsilon"].get<double>(),
                  qhull["best"][r]["epsilon"].get<double>(), 1e-13)
          << object << " rank " << r;
    }
    const auto fast_groups = tie_groups(fast["best"], 1e-12);
    const auto qhull_groups = tie_groups(qhull["best"], 1e-12);
    ASSERT_EQ(fast_groups.size(), qhull_groups.size()) << object;
    for (std::size_t g = 0; g + 1 < fast_groups.size(); ++g) {
      EXPECT_EQ(fast_groups[g], qhull_groups[g]) << object << " tie group " << g;
    }
    for (const auto& [q, value] : fast["quantiles"].items()) {
      EXPECT_NEAR(value.get<double>(), qhull["quantiles"][q].get<double>(), 1e-13)
          << object << " quantile " << q;
    }
  }
}

}  // namespace
