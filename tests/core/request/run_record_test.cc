#include "core/request/run_record.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "core/common/random.h"
#include "core/quality/fast_grasp_evaluator.h"
#include "tests/common/test_objects.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(RunRecordTest, AVolumeOutOfReachIsARequestError) {
  PlanParameters parameters;
  parameters.contact_model.metric = QualityMetric::kLinf;
  parameters.search.fingers = 5;
  parameters.measures.sort_by = GraspSortKey::kVolume;
  EXPECT_THAT([&] { validate_plan_parameters(parameters); },
              ThrowsMessage<FieldError>(HasSubstr("volume_quality: the L-infinity wrench space")));
}

std::vector<GraspRecord> some_records(const GraspProblem& problem) {
  FastGraspEvaluator evaluator(problem);
  std::vector<GraspRecord> records;
  Random rng(3);
  while (records.size() < 12) {
    Grasp g{static_cast<std::int32_t>(rng.uniform_index(300)),
            static_cast<std::int32_t>(rng.uniform_index(300)),
            static_cast<std::int32_t>(rng.uniform_index(300)),
            static_cast<std::int32_t>(rng.uniform_index(300))};
    const double e = evaluator.epsilon(g);
    if (e > 0.0) records.push_back(grasp_record(problem.points(), g, e));
  }
  std::sort(records.begin(), records.end(),
            [](const GraspRecord& a, const GraspRecord& b) { return a.epsilon > b.epsilon; });
  return records;
}

TEST(RunRecordTest, RecordsAreMeasuredSortedAndReproducible) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 2), ContactModel{});
  const std::vector<GraspRecord> records = some_records(problem);
  PlanParameters parameters;
  parameters.measures.robust_samples = 20;
  parameters.measures.robust_radius = 0.3;
  for (const GraspSortKey key : {GraspSortKey::kEpsilon, GraspSortKey::kVolume,
                                 GraspSortKey::kRobustMean, GraspSortKey::kRobustP10}) {
    parameters.measures.sort_by = key;
    auto sorted = records;
    measure_and_sort(sorted, problem, parameters);
    auto again = records;
    measure_and_sort(again, problem, parameters);
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      ASSERT_TRUE(sorted[i].measures.robust_mean.has_value());
      EXPECT_EQ(sorted[i].measures.volume.has_value(), key == GraspSortKey::kVolume);
      EXPECT_EQ(sorted[i].indices, again[i].indices);
      EXPECT_EQ(*sorted[i].measures.robust_mean, *again[i].measures.robust_mean);
    }
    auto figure = [&](const GraspRecord& g) {
      switch (key) {
        case GraspSortKey::kVolume:
          return *g.measures.volume;
        case GraspSortKey::kRobustMean:
          return *g.measures.robust_mean;
        case GraspSortKey::kRobustP10:
          return *g.measures.robust_p10;
        default:
          return g.epsilon;
      }
    };
    for (std::size_t i = 1; i < sorted.size(); ++i)
      EXPECT_GE(figure(sorted[i - 1]), figure(sorted[i])) << to_string(key) << " rank " << i;
  }
  // Without any measure asked for, nothing is computed and the order stays.
  auto plain = records;
  measure_and_sort(plain, problem, PlanParameters{});
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].indices, records[i].indices);
    EXPECT_FALSE(plain[i].measures.volume || plain[i].measures.robust_mean);
  }
}

TEST(RunRecordTest, StoppedMeasuresSayWhere) {
  const GraspProblem problem(testing::ellipsoid_points(300, 1.5, 1.0, 0.7, 2), ContactModel{});
  PlanParameters parameters;
  parameters.measures.robust_samples = 20;
  parameters.measures.robust_radius = 0.3;
  auto records = some_records(problem);
  int asks = 0;
  EXPECT_FALSE(measure_and_sort(records, problem, parameters, [&] { return ++asks <= 5; }));
  for (std::size_t i = 0; i < records.size(); ++i)
    EXPECT_EQ(records[i].measures.robust_mean.has_value(), i < 5) << i;
  auto whole = some_records(problem);
  EXPECT_TRUE(measure_and_sort(whole, problem, parameters, [] { return true; }));
}

}  // namespace
}  // namespace graspga
