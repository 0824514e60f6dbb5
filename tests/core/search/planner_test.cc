#include "core/search/planner.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/quality/fast_grasp_evaluator.h"
#include "core/search/search.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

struct ConstraintCase {
  std::string name;
  HandConstraints constraints;
};

std::vector<ConstraintCase> constraint_cases() {
  std::vector<ConstraintCase> cases;
  HandConstraints span;
  span.max_span = 1.6;
  cases.push_back({"max_span", span});
  HandConstraints separation;
  separation.min_separation = 0.6;
  cases.push_back({"min_separation", separation});
  HandConstraints table;  // the object stands on a table at z = -0.4: nothing below it
  table.excluded_halfspaces.push_back({Eigen::Vector3d(0, 0, -1), 0.4});
  cases.push_back({"exclude_halfspace", table});
  HandConstraints box;
  box.excluded_boxes.push_back({Eigen::Vector3d(0.6, -2, -2), Eigen::Vector3d(2, 2, 2)});
  cases.push_back({"exclude_box", box});
  HandConstraints approach;
  approach.approach = ApproachCone{Eigen::Vector3d(-1, 0, 0), 120.0};
  cases.push_back({"approach", approach});
  HandConstraints all = table;
  all.max_span = 2.2;
  all.min_separation = 0.3;
  all.excluded_boxes = box.excluded_boxes;
  cases.push_back({"all", all});
  return cases;
}

ContactModel model() {
  ContactModel m;
  m.friction_half_angle_deg = 15.0;
  return m;
}

SearchParameters search(SearchMethod method, int fingers) {
  SearchParameters s;
  s.method = method;
  s.fingers = fingers;
  s.population = 40;
  s.generations = 25;
  s.seed = 11;
  return s;
}

// Every D, every constraint, every method: each grasp found keeps the constraints, its epsilon
// is the unconstrained evaluator's on the whole object, and each generation's best is allowed.
TEST(PlannerTest, EveryGraspFoundKeepsEveryConstraint) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 21), model());
  FastGraspEvaluator reference(problem);
  for (const ConstraintCase& c : constraint_cases()) {
    for (int fingers = kMinFingers; fingers <= kMaxFingers; ++fingers) {
      std::size_t found = 0;
      for (const SearchMethod method :
           {SearchMethod::kGeneticAlgorithm, SearchMethod::kRandomSearch, SearchMethod::kExplore,
            SearchMethod::kClimb}) {
        const std::string what = c.name + " D=" + std::to_string(fingers) + " " + to_string(method);
        Random rng(11);
        int reports = 0;
        const SearchResult result = plan_search(
            problem, search(method, fingers), c.constraints, EvaluatorKind::kFast, rng,
            [&](const GenerationReport& report) {
              ++reports;
              EXPECT_EQ(report.best_grasp.fingers(), fingers) << what;
              if (report.best_epsilon > 0.0) {
                EXPECT_EQ(constraint_violation(c.constraints, problem.points(), report.best_grasp),
                          "")
                    << what;
              }
              return true;
            });
        EXPECT_EQ(reports, 26) << what;
        for (const ArchivedGrasp& grasp : result.archive.best(result.archive.size())) {
          ASSERT_EQ(grasp.indices.fingers(), fingers) << what;
          EXPECT_EQ(constraint_violation(c.constraints, problem.points(), grasp.indices), "")
              << what;
          EXPECT_EQ(grasp.epsilon, reference.epsilon(grasp.indices)) << what;
        }
        found += result.archive.size();
      }
      EXPECT_GT(found, 0u) << c.name << " D=" << fingers;
    }
  }
}

TEST(PlannerTest, WithoutConstraintsItIsTheSearchToTheBit) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 21), model());
  for (const SearchMethod method : {SearchMethod::kGeneticAlgorithm, SearchMethod::kRandomSearch,
                                    SearchMethod::kExplore, SearchMethod::kClimb}) {
    Random a(5), b(5);
    const SearchResult planned =
        plan_search(problem, search(method, 4), HandConstraints{}, EvaluatorKind::kFast, a);
    FastGraspEvaluator evaluator(problem);
    const SearchResult direct = run_search(evaluator, problem.points(), search(method, 4), b);
    const auto x = planned.archive.best(1000), y = direct.archive.best(1000);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].indices, y[i].indices);
      EXPECT_EQ(x[i].epsilon, y[i].epsilon);
    }
    EXPECT_EQ(planned.evaluations, direct.evaluations);
  }
}

TEST(PlannerTest, TooFewPointsLeftIsAnErrorAndNoFeasibleGraspAnEmptyResult) {
  const GraspProblem problem(testing::ellipsoid_points(200, 1.5, 1.0, 0.7, 22), model());
  HandConstraints nearly_all;
  nearly_all.excluded_boxes.push_back({Eigen::Vector3d(-9, -9, -9), Eigen::Vector3d(9, 9, 9)});
  Random rng(1);
  try {
    plan_search(problem, search(SearchMethod::kRandomSearch, 3), nearly_all, EvaluatorKind::kFast,
                rng);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "the hand constraints leave 0 of 200 points; a 3-finger grasp needs at least 3");
  }
  HandConstraints tiny_hand;  // no two contacts within 1e-6: nothing is feasible
  tiny_hand.max_span = 1e-6;
  for (const SearchMethod method : {SearchMethod::kGeneticAlgorithm, SearchMethod::kRandomSearch,
                                    SearchMethod::kExplore, SearchMethod::kClimb}) {
    Random r(2);
    const SearchResult result =
        plan_search(problem, search(method, 4), tiny_hand, EvaluatorKind::kFast, r);
    EXPECT_EQ(result.archive.size(), 0u);
    EXPECT_EQ(result.generations.size(), 26u);
  }
  HandConstraints bad;
  bad.max_span = -1.0;
  EXPECT_THROW(plan_search(problem, search(SearchMethod::kGeneticAlgorithm, 4), bad,
                           EvaluatorKind::kFast, rng),
               std::invalid_argument);
}

TEST(PlannerTest, TheQhullReferenceFindsTheSameConstrainedGrasps) {
  const GraspProblem problem(testing::ellipsoid_points(120, 1.5, 1.0, 0.7, 23), model());
  const HandConstraints all = constraint_cases().back().constraints;
  for (int fingers = kMinFingers; fingers <= kMaxFingers; ++fingers) {
    Random a(9), b(9);
    // Random search: the same grasps whatever the evaluator (a GA could part ways on a tie).
    SearchParameters s = search(SearchMethod::kRandomSearch, fingers);
    s.generations = 8;
    const auto fast = plan_search(problem, s, all, EvaluatorKind::kFast, a).archive.best(50);
    const auto qhull = plan_search(problem, s, all, EvaluatorKind::kQhull, b).archive.best(50);
    ASSERT_EQ(fast.size(), qhull.size()) << fingers;
    for (std::size_t i = 0; i < fast.size(); ++i) {
      EXPECT_EQ(fast[i].indices, qhull[i].indices) << fingers;
      EXPECT_NEAR(fast[i].epsilon, qhull[i].epsilon, 1e-9 * qhull[i].epsilon) << fingers;
    }
  }
}

}  // namespace
}  // namespace graspga
