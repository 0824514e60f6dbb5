#include "io/cgal_normal_estimation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/common/random.h"
#include "core/geometry/normal_estimation.h"
#include "io/object_source.h"

namespace graspga {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

struct Agreement {
  double inward = 0.0;        // fraction with dot(estimated, true) > 0
  double median_degrees = 0;  // median angle to the true normal
};

Agreement agreement(const Eigen::Matrix3Xd& estimated, const Eigen::Matrix3Xd& truth) {
  std::vector<double> angles;
  Eigen::Index inward = 0;
  for (Eigen::Index i = 0; i < truth.cols(); ++i) {
    const double c = std::clamp(estimated.col(i).dot(truth.col(i)), -1.0, 1.0);
    inward += c > 0.0;
    angles.push_back(std::acos(c) * 180.0 / M_PI);
  }
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  return {static_cast<double>(inward) / static_cast<double>(truth.cols()),
          angles[angles.size() / 2]};
}

// The bundled meshes sampled with their face normals: the estimate from positions alone points
// inward at 99.9 % of points or more, within the stated median angle, as CGAL's jet fit and MST
// do (the figures of docs/performance.md, "Big objects", are of these objects).
struct BundledCase {
  std::string name;
  double median_degrees;  // the bound pinned for estimate_inward_normals()
};

class BundledNormalsTest : public ::testing::TestWithParam<BundledCase> {};

TEST_P(BundledNormalsTest, PointInwardLikeCgalsReference) {
  Random rng(3);
  const LoadedObject object = load_object(GetParam().name, 20000, rng);
  const Agreement ours =
      agreement(estimate_inward_normals(object.points.positions), object.points.normals);
  const Agreement cgal =
      agreement(estimate_inward_normals_cgal(object.points.positions), object.points.normals);
  RecordProperty("inward", std::to_string(ours.inward));
  RecordProperty("median_degrees", std::to_string(ours.median_degrees));
  EXPECT_GE(ours.inward, 0.999) << GetParam().name;
  EXPECT_LT(ours.median_degrees, GetParam().median_degrees) << GetParam().name;
  EXPECT_GE(cgal.inward, 0.999) << GetParam().name;
  std::printf("%s: inward %.5f (CGAL %.5f), median angle %.3f deg (CGAL %.3f)\n",
              GetParam().name.c_str(), ours.inward, cgal.inward, ours.median_degrees,
              cgal.median_degrees);
}

INSTANTIATE_TEST_SUITE_P(Bundled, BundledNormalsTest,
                         ::testing::Values(BundledCase{"duck", 4.0},
                                           BundledCase{"ellipsoid42", 0.5},
                                           BundledCase{"torus", 4.0}),
                         [](const auto& info) { return info.param.name; });

TEST(CgalNormalEstimationTest, RejectsWhatTheFastOneRejects) {
  const Eigen::Matrix3Xd three = Eigen::Matrix3Xd::Identity(3, 3);
  EXPECT_THAT(
      [&] { estimate_inward_normals_cgal(three); },
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "point cloud for normal estimation: has 3 points; a 4-finger grasp needs at least 4")));
  const Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 10);
  EXPECT_THAT([&] { estimate_inward_normals_cgal(same); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("normal estimation: only 1 distinct position among 10 points")));
}

}  // namespace
}  // namespace graspga
