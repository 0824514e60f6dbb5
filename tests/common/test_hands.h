#pragma once
// "pinch", the two-finger hand the hand tests build by hand: fingers a (the thumb) and b, 2 cm
// either side of the palm, each on one revolute joint about x whose child is its tip link.

#include <string>

namespace graspga::testing {

/// The pinch hand's URDF; `tip_collision` is each tip link's content (empty: a bare
/// `<link name="a_tip"/>`).
inline std::string pinch_urdf(const std::string& tip_collision = "") {
  const auto tip = [&](const std::string& name) {
    return tip_collision.empty() ? "<link name=\"" + name + "\"/>"
                                 : "<link name=\"" + name + "\">" + tip_collision + "</link>";
  };
  return R"(<robot name="pinch">
  <link name="palm"/>
  <joint name="a" type="revolute"><parent link="palm"/><child link="a_tip"/>
    <origin xyz="0 0.02 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  )" + tip("a_tip") +
         R"(
  <joint name="b" type="revolute"><parent link="palm"/><child link="b_tip"/>
    <origin xyz="0 -0.02 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  )" + tip("b_tip") +
         "\n</robot>";
}

/// The pinch hand's description (its URDF as pinch.urdf beside it).
inline const char* const kPinchDescription = R"(name: pinch
urdf: pinch.urdf
palm: palm
fingers:
  - {name: a, tip: a_tip, radius: 0.01, thumb: true}
  - {name: b, tip: b_tip, radius: 0.01}
)";

}  // namespace graspga::testing
