// Hand models: the bundled hands' chains, limits and links, forward kinematics against poses
// computed by hand from the URDFs' figures, and every description error named.
#include "hand/model/hand_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "hand/fitting/hand_kinematics.h"
#include "hand/model/bundled_hands.h"
#include "tests/common/test_hands.h"

namespace graspga::hand {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::VectorXd joints_named(const HandModel& hand, const std::map<std::string, double>& values) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(hand.joints().size()));
  for (std::size_t j = 0; j < hand.joints().size(); ++j) {
    const auto found = values.find(hand.joints()[j].name);
    if (found != values.end()) q[static_cast<Eigen::Index>(j)] = found->second;
  }
  return q;
}

int finger_named(const HandModel& hand, const std::string& name) {
  for (std::size_t f = 0; f < hand.fingers().size(); ++f) {
    if (hand.fingers()[f].description.name == name) return static_cast<int>(f);
  }
  ADD_FAILURE() << "no finger " << name;
  return 0;
}

TEST(BundledHandsTest, TheAllegroAfterHandHasFourFingersAndSixteenJoints) {
  const HandModel& hand = bundled_hand("allegro4");
  EXPECT_EQ(hand.fingers().size(), 4u);
  EXPECT_EQ(hand.joints().size(), 16u);
  EXPECT_EQ(hand.fingers()[static_cast<std::size_t>(hand.thumb())].description.name, "thumb");
  for (const Finger& finger : hand.fingers()) EXPECT_EQ(finger.joints.size(), 4u);
  EXPECT_EQ(hand.joints()[0].name, "thumb_joint_0");
  EXPECT_DOUBLE_EQ(hand.joints()[0].lower, 0.263);
  EXPECT_DOUBLE_EQ(hand.joints()[0].upper, 1.396);
  // The palm and 4 x (4 links and a tip), each with one shape.
  EXPECT_EQ(hand.links().size(), 21u);
  for (const HandLink& link : hand.links()) EXPECT_EQ(link.shapes.size(), 1u) << link.name;
}

TEST(BundledHandsTest, TheBarrettAfterHandHasThreeFingersAndEightJoints) {
  const HandModel& hand = bundled_hand("barrett3");
  EXPECT_EQ(hand.fingers().size(), 3u);
  EXPECT_EQ(hand.joints().size(), 8u);
  EXPECT_EQ(bundled_hand_names(), (std::vector<std::string>{"allegro4", "barrett3"}));
}

TEST(BundledHandsTest, AnUnknownNameListsTheBundledHands) {
  EXPECT_THAT([] { bundled_hand("shadow"); },
              ThrowsMessage<HandModelError>("no bundled hand 'shadow' (allegro4 or barrett3)"));
}

// Poses computed by hand from allegro4.urdf's figures.
TEST(HandKinematicsTest, AllegroTipsMatchPosesComputedByHand) {
  const HandModel& hand = bundled_hand("allegro4");
  HandKinematics kinematics(hand);
  const double length = 0.0164 + 0.054 + 0.0384 + 0.0267;
  // Straight: the index finger leans out by its base's roll of 0.0873 rad about -x.
  const Eigen::Vector3d index =
      kinematics.tip_in_palm(finger_named(hand, "index"), joints_named(hand, {}));
  EXPECT_NEAR(index.x(), 0.0, 1e-12);
  EXPECT_NEAR(index.y(), 0.0435 + length * std::sin(0.0873), 1e-12);
  EXPECT_NEAR(index.z(), -0.001542 + length * std::cos(0.0873), 1e-12);
  // The middle finger's joint 1 at 90 degrees: the rest of the finger points along +x.
  const Eigen::Vector3d middle = kinematics.tip_in_palm(
      finger_named(hand, "middle"), joints_named(hand, {{"middle_joint_1", M_PI / 2}}));
  EXPECT_NEAR(middle.x(), 0.054 + 0.0384 + 0.0267, 1e-12);
  EXPECT_NEAR(middle.y(), 0.0, 1e-12);
  EXPECT_NEAR(middle.z(), 0.0007 + 0.0164, 1e-12);
  // Joint 0 turns the bent finger about its own axis: joint 1 at 90, joint 0 at 90 -> along +y.
  const Eigen::Vector3d turned = kinematics.tip_in_palm(
      finger_named(hand, "middle"),
      joints_named(hand, {{"middle_joint_0", M_PI / 2}, {"middle_joint_1", M_PI / 2}}));
  EXPECT_NEAR(turned.x(), 0.0, 1e-12);
  EXPECT_NEAR(turned.y(), 0.054 + 0.0384 + 0.0267, 1e-12);
}

TEST(HandKinematicsTest, BarrettTipsMatchPosesComputedByHand) {
  const HandModel& hand = bundled_hand("barrett3");
  HandKinematics kinematics(hand);
  // Open flat: base 25 mm out, 50 mm to the proximal joint (30 mm up), 70 mm, then 48 mm bent
  // up by 0.733 rad.
  const Eigen::Vector3d thumb =
      kinematics.tip_in_palm(finger_named(hand, "thumb"), joints_named(hand, {}));
  EXPECT_NEAR(thumb.x(), 0.025 + 0.05 + 0.07 + 0.048 * std::cos(0.733), 1e-12);
  EXPECT_NEAR(thumb.y(), 0.0, 1e-12);
  EXPECT_NEAR(thumb.z(), 0.03 + 0.048 * std::sin(0.733), 1e-12);
  // Proximal at 90 degrees: the finger points up, the distal link bent towards the palm's axis.
  const Eigen::Vector3d up = kinematics.tip_in_palm(
      finger_named(hand, "thumb"), joints_named(hand, {{"thumb_proximal", M_PI / 2}}));
  EXPECT_NEAR(up.x(), 0.075 - 0.048 * std::sin(0.733), 1e-12);
  EXPECT_NEAR(up.z(), 0.03 + 0.07 + 0.048 * std::cos(0.733), 1e-12);
  // F1's spread of 90 degrees about -z turns it from -x to +y.
  const Eigen::Vector3d f1 = kinematics.tip_in_palm(finger_named(hand, "f1"),
                                                    joints_named(hand, {{"f1_spread", M_PI / 2}}));
  EXPECT_NEAR(f1.x(), -0.025, 1e-12);
  EXPECT_NEAR(f1.y(), 0.025 + 0.05 + 0.07 + 0.048 * std::cos(0.733), 1e-12);
}

TEST(HandKinematicsTest, JacobianMatchesFiniteDifferences) {
  const HandModel& hand = bundled_hand("allegro4");
  HandKinematics kinematics(hand);
  const Eigen::VectorXd q = hand.middle_pose();
  for (int f = 0; f < 4; ++f) {
    Eigen::Matrix3Xd jacobian;
    kinematics.tip_in_palm(f, q, &jacobian);
    const Finger& finger = hand.fingers()[static_cast<std::size_t>(f)];
    for (std::size_t j = 0; j < finger.joints.size(); ++j) {
      Eigen::VectorXd plus = q, minus = q;
      plus[finger.joints[j]] += 1e-6;
      minus[finger.joints[j]] -= 1e-6;
      const Eigen::Vector3d numeric =
          (kinematics.tip_in_palm(f, plus) - kinematics.tip_in_palm(f, minus)) / 2e-6;
      EXPECT_LT((numeric - jacobian.col(static_cast<Eigen::Index>(j))).norm(), 1e-8);
    }
  }
}

TEST(HandKinematicsTest, LinkFramesEndAtTheTips) {
  const HandModel& hand = bundled_hand("allegro4");
  HandKinematics kinematics(hand);
  const Eigen::VectorXd q = hand.middle_pose();
  std::vector<Eigen::Isometry3d> frames;
  kinematics.link_frames(q, frames);
  for (std::size_t l = 0; l < hand.links().size(); ++l) {
    const HandLink& link = hand.links()[l];
    for (std::size_t f = 0; f < hand.fingers().size(); ++f) {
      if (link.name == hand.fingers()[f].description.tip) {
        EXPECT_LT((frames[l].translation() - kinematics.tip_in_palm(static_cast<int>(f), q)).norm(),
                  1e-15);
      }
    }
  }
}

const std::string kTwoFingers = testing::pinch_urdf();
const char* const kTwoFingerDescription = testing::kPinchDescription;

TEST(HandModelTest, ASmallUserHandParses) {
  const HandModel hand(kTwoFingers, parse_hand_description(kTwoFingerDescription));
  EXPECT_EQ(hand.name(), "pinch");
  EXPECT_EQ(hand.joints().size(), 2u);
  EXPECT_DOUBLE_EQ(hand.description().pre_grasp_opening, 0.5);
}

TEST(HandModelTest, DescriptionErrorsNameTheKey) {
  const std::string base = kTwoFingerDescription;
  EXPECT_THAT([] { parse_hand_description("[1, 2"); },
              ThrowsMessage<HandModelError>(HasSubstr("hand description: not YAML (line 1")));
  EXPECT_THAT([&] { parse_hand_description(base + "colour: red\n"); },
              ThrowsMessage<HandModelError>("hand description: unknown key 'colour'"));
  EXPECT_THAT([] { parse_hand_description("name: x\nurdf: x.urdf\nfingers: []\n"); },
              ThrowsMessage<HandModelError>("hand 'x': missing key 'palm'"));
  std::string no_thumb = base;
  no_thumb.replace(no_thumb.find(", thumb: true"), 13, "");
  EXPECT_THAT([&] { parse_hand_description(no_thumb); },
              ThrowsMessage<HandModelError>(
                  "hand 'pinch': exactly one finger must be the thumb (thumb: true), not 0"));
  std::string flat = base;
  flat.replace(flat.find("radius: 0.01,"), 13, "radius: 0,");
  EXPECT_THAT(
      [&] { parse_hand_description(flat); },
      ThrowsMessage<HandModelError>("hand 'pinch', finger 1: radius must be above 0 (metres)"));
  EXPECT_THAT([&] { parse_hand_description(base + "pre_grasp: {opening: 2}\n"); },
              ThrowsMessage<HandModelError>("hand 'pinch', pre_grasp: opening must be in [0, 1]"));
}

TEST(HandModelTest, UrdfErrorsNameTheLinkOrJoint) {
  HandDescription description = parse_hand_description(kTwoFingerDescription);
  EXPECT_THAT([&] { HandModel("<robot", description); },
              ThrowsMessage<HandModelError>(
                  "the URDF of hand 'pinch' is invalid: Failed to read Element name"));
  description.palm = "wrist";
  EXPECT_THAT([&] { HandModel(kTwoFingers, description); },
              ThrowsMessage<HandModelError>("the URDF has no palm link 'wrist'"));
  description = parse_hand_description(kTwoFingerDescription);
  description.fingers[1].tip = "c_tip";
  EXPECT_THAT([&] { HandModel(kTwoFingers, description); },
              ThrowsMessage<HandModelError>("the URDF has no tip link 'c_tip' of finger 'b'"));
  description = parse_hand_description(kTwoFingerDescription);
  description.open_pose["z"] = 1.0;
  EXPECT_THAT([&] { HandModel(kTwoFingers, description); },
              ThrowsMessage<HandModelError>("open_pose names joint 'z', not a finger's"));
  std::string continuous = kTwoFingers;
  continuous.replace(continuous.find("type=\"revolute\""), 15, "type=\"continuous\"");
  EXPECT_THAT([&] { HandModel(continuous, parse_hand_description(kTwoFingerDescription)); },
              ThrowsMessage<HandModelError>(
                  "joint 'a' is neither revolute, prismatic nor fixed; a hand's joints must be"));
  std::string meshed = kTwoFingers;
  meshed.replace(meshed.find("<link name=\"a_tip\"/>"), 20,
                 "<link name=\"a_tip\"><collision><geometry><mesh filename=\"a.stl\"/></geometry>"
                 "</collision></link>");
  EXPECT_THAT([&] { HandModel(meshed, parse_hand_description(kTwoFingerDescription)); },
              ThrowsMessage<HandModelError>(HasSubstr("link 'a_tip' has mesh collision geometry")));
}

}  // namespace
}  // namespace graspga::hand
