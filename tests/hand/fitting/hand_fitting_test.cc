// Hand fitting: contact sets placed by the hand's own kinematics fit to 1e-6 m; sets out of
// reach, through the object or across the table do not, and say why.
#include "hand/fitting/hand_fitting.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "hand/model/bundled_hands.h"

namespace graspga::hand {
namespace {

using ::testing::HasSubstr;

/// A reachable contact set: the hand at random joint angles (no two fingers touching) and a
/// random palm pose, each contact one radius from its tip centre along a random direction.
struct PlacedGrasp {
  HandState state;
  std::vector<Eigen::Vector3d> contacts, normals;
};

PlacedGrasp place_grasp(const HandModel& hand, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  HandKinematics kinematics(hand);
  HandCollision collision(hand, HandConstraints{});
  std::vector<Eigen::Isometry3d> frames;
  PlacedGrasp grasp;
  for (;;) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(hand.joints().size()));
    for (std::size_t j = 0; j < hand.joints().size(); ++j) {
      const HandJoint& joint = hand.joints()[j];
      q[static_cast<Eigen::Index>(j)] = joint.lower + unit(rng) * (joint.upper - joint.lower);
    }
    kinematics.link_frames(q, frames);
    collision.place(Eigen::Isometry3d::Identity(), frames);
    if (collision.finger_collision().empty()) {
      grasp.state.joints = q;
      break;
    }
  }
  const Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  grasp.state.palm = Eigen::Isometry3d::Identity();
  grasp.state.palm.linear() =
      Eigen::AngleAxisd(3.0 * unit(rng), axis.normalized()).toRotationMatrix();
  grasp.state.palm.translation() = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.1;
  for (std::size_t f = 0; f < hand.fingers().size(); ++f) {
    const Eigen::Vector3d tip =
        grasp.state.palm * kinematics.tip_in_palm(static_cast<int>(f), grasp.state.joints);
    const Eigen::Vector3d inward =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    grasp.contacts.push_back(tip + hand.fingers()[f].description.radius * inward);
    grasp.normals.push_back(inward);
  }
  return grasp;
}

class SyntheticFitTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SyntheticFitTest, ContactsPlacedByTheHandsKinematicsFitToAMicrometre) {
  const HandModel& hand = bundled_hand(GetParam());
  HandFitter fitter(hand, Eigen::Matrix3Xd(3, 0), FitSettings{});
  int fitted = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    const PlacedGrasp grasp = place_grasp(hand, rng);
    FitOutcome outcome;
    const auto configuration = fitter.fit(grasp.contacts, grasp.normals, &outcome);
    ASSERT_TRUE(configuration) << "seed " << seed << ": " << outcome.rejection;
    ++fitted;
    ASSERT_EQ(configuration->tip_distances.size(), hand.fingers().size());
    for (double distance : configuration->tip_distances) EXPECT_LT(distance, 1e-6) << seed;
    for (std::size_t j = 0; j < hand.joints().size(); ++j) {
      EXPECT_GE(configuration->joint_positions[j], hand.joints()[j].lower);
      EXPECT_LE(configuration->joint_positions[j], hand.joints()[j].upper);
      EXPECT_GE(configuration->pre_grasp_positions[j], hand.joints()[j].lower);
      EXPECT_LE(configuration->pre_grasp_positions[j], hand.joints()[j].upper);
    }
    EXPECT_NEAR(configuration->palm.orientation.norm(), 1.0, 1e-12);
    EXPECT_GE(configuration->palm.orientation.w(), 0.0);
  }
  EXPECT_EQ(fitted, 40);
}

INSTANTIATE_TEST_SUITE_P(BundledHands, SyntheticFitTest, ::testing::ValuesIn(bundled_hand_names()));

TEST(HandFitterTest, AnObjectInMillimetresGetsTheSameHandInMillimetres) {
  const HandModel& hand = bundled_hand("allegro4");
  std::mt19937_64 rng(21);
  const PlacedGrasp grasp = place_grasp(hand, rng);
  HandFitter metres(hand, Eigen::Matrix3Xd(3, 0), FitSettings{});
  FitSettings in_mm;
  in_mm.metres_per_unit = 0.001;
  HandFitter millimetres(hand, Eigen::Matrix3Xd(3, 0), in_mm);
  std::vector<Eigen::Vector3d> contacts_mm;
  for (const Eigen::Vector3d& c : grasp.contacts) contacts_mm.push_back(c * 1000.0);
  const auto a = metres.fit(grasp.contacts, grasp.normals);
  const auto b = millimetres.fit(contacts_mm, grasp.normals);
  ASSERT_TRUE(a && b);
  EXPECT_LT((b->palm.position - 1000.0 * a->palm.position).norm(), 1e-6);  // mm
  EXPECT_LT(b->palm.orientation.angularDistance(a->palm.orientation), 1e-9);
  EXPECT_EQ(b->fingers, a->fingers);
  for (std::size_t j = 0; j < a->joint_positions.size(); ++j) {
    EXPECT_NEAR(b->joint_positions[j], a->joint_positions[j], 1e-9);
  }
  for (double distance : b->tip_distances) EXPECT_LT(distance, 1e-3);  // mm: a micrometre
}

TEST(HandFitterTest, ContactsOutOfReachDoNotFit) {
  const HandModel& hand = bundled_hand("allegro4");
  HandFitter fitter(hand, Eigen::Matrix3Xd(3, 0), FitSettings{});
  const std::vector<Eigen::Vector3d> contacts = {
      {0.5, 0, 0}, {-0.5, 0, 0}, {0, 0.5, 0}, {0, -0.5, 0}};
  const std::vector<Eigen::Vector3d> normals = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}};
  FitOutcome outcome;
  EXPECT_FALSE(fitter.fit(contacts, normals, &outcome));
  EXPECT_EQ(outcome.assignments, 24);
  EXPECT_EQ(outcome.solves, 72);
  EXPECT_THAT(outcome.rejection, HasSubstr("mm from its target"));
}

TEST(HandFitterTest, AContactCountOtherThanTheFingersIsAnError) {
  const HandModel& hand = bundled_hand("barrett3");
  HandFitter fitter(hand, Eigen::Matrix3Xd(3, 0), FitSettings{});
  const std::vector<Eigen::Vector3d> four(4, Eigen::Vector3d::Zero());
  EXPECT_THROW(fitter.fit(four, four), std::invalid_argument);
}

TEST(HandFitterTest, AnObjectFillingTheHandsSpaceLeavesNoFit) {
  const HandModel& hand = bundled_hand("allegro4");
  std::mt19937_64 rng(7);
  const PlacedGrasp grasp = place_grasp(hand, rng);
  // A dense block of points about the palm: any palm near the contacts holds some of them.
  std::vector<Eigen::Vector3d> block;
  for (int x = -30; x <= 30; ++x) {
    for (int y = -30; y <= 30; ++y) {
      for (int z = -30; z <= 30; ++z) {
        const Eigen::Vector3d p =
            grasp.state.palm * Eigen::Vector3d(0.005 * x, 0.005 * y, 0.005 * z);
        bool near_tip = false;
        for (const Eigen::Vector3d& c : grasp.contacts) near_tip |= (p - c).norm() < 0.03;
        if (!near_tip) block.push_back(p);
      }
    }
  }
  Eigen::Matrix3Xd points(3, static_cast<Eigen::Index>(block.size()));
  for (std::size_t i = 0; i < block.size(); ++i)
    points.col(static_cast<Eigen::Index>(i)) = block[i];
  HandFitter free_fitter(hand, Eigen::Matrix3Xd(3, 0), FitSettings{});
  ASSERT_TRUE(free_fitter.fit(grasp.contacts, grasp.normals));
  HandFitter fitter(hand, points, FitSettings{});
  FitOutcome outcome;
  EXPECT_FALSE(fitter.fit(grasp.contacts, grasp.normals, &outcome));
  // Pushed out of the block, the hand leaves its targets: either is the reason given.
  EXPECT_THAT(outcome.rejection,
              ::testing::AnyOf(HasSubstr("an object point lies"), HasSubstr("from its target")));
}

TEST(HandFitterTest, ATablePlaneThroughThePalmLeavesNoFitAndNamesIt) {
  const HandModel& hand = bundled_hand("barrett3");
  std::mt19937_64 rng(3);
  const PlacedGrasp grasp = place_grasp(hand, rng);
  // Everything beyond the plane through the contacts' lowest point is the table.
  FitSettings settings;
  double lowest = 1e9;
  for (const Eigen::Vector3d& c : grasp.contacts) lowest = std::min(lowest, c.z());
  settings.scene.excluded_halfspaces.push_back({Eigen::Vector3d(0, 0, -1), -(lowest - 0.002)});
  // The contacts stay above the table, and any palm behind them reaches below it or not at all.
  settings.scene.excluded_halfspaces.push_back({Eigen::Vector3d(0, 0, 1), lowest + 0.02});
  HandFitter fitter(hand, Eigen::Matrix3Xd(3, 0), settings);
  FitOutcome outcome;
  EXPECT_FALSE(fitter.fit(grasp.contacts, grasp.normals, &outcome));
  EXPECT_THAT(outcome.rejection, HasSubstr("enters excluded half-space"));
}

TEST(RigidAlignmentTest, RecoversAKnownMotion) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  motion.translation() = Eigen::Vector3d(0.3, -0.2, 0.1);
  const std::vector<Eigen::Vector3d> from = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<Eigen::Vector3d> to;
  for (const auto& p : from) to.push_back(motion * p);
  EXPECT_TRUE(rigid_alignment(from, to).isApprox(motion, 1e-12));
}

}  // namespace
}  // namespace graspga::hand
