// The hand description's YAML (docs/hands.md, "The description"), parsed with yaml-cpp.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "hand/model/hand_model.h"

namespace graspga::hand {
namespace {

void only_keys(const YAML::Node& node, const std::set<std::string>& keys,
               const std::string& where) {
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (keys.count(key) == 0) throw HandModelError(where + ": unknown key '" + key + "'");
  }
}

template <typename T>
T required(const YAML::Node& node, const std::string& key, const std::string& where) {
  if (!node[key]) throw HandModelError(where + ": missing key '" + key + "'");
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw HandModelError(where + ": key '" + key + "' has the wrong kind of value");
  }
}

}  // namespace

HandDescription parse_hand_description(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw HandModelError("hand description: not YAML (line " + std::to_string(error.mark.line + 1) +
                         ": " + error.msg + ")");
  }
  if (!root.IsMap()) throw HandModelError("hand description: expected a mapping of keys");
  only_keys(root, {"name", "urdf", "palm", "fingers", "pre_grasp"}, "hand description");
  HandDescription description;
  description.name = required<std::string>(root, "name", "hand description");
  const std::string where = "hand '" + description.name + "'";
  description.urdf = required<std::string>(root, "urdf", where);
  description.palm = required<std::string>(root, "palm", where);
  const YAML::Node fingers = root["fingers"];
  if (!fingers || !fingers.IsSequence()) throw HandModelError(where + ": 'fingers' must be a list");
  std::set<std::string> names;
  int thumbs = 0;
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    const YAML::Node node = fingers[i];
    const std::string at = where + ", finger " + std::to_string(i + 1);
    if (!node.IsMap()) throw HandModelError(at + ": expected a mapping");
    only_keys(node, {"name", "tip", "radius", "thumb"}, at);
    FingerDescription finger;
    finger.name = required<std::string>(node, "name", at);
    finger.tip = required<std::string>(node, "tip", at);
    finger.radius = required<double>(node, "radius", at);
    finger.thumb = node["thumb"] ? required<bool>(node, "thumb", at) : false;
    if (!(std::isfinite(finger.radius) && finger.radius > 0.0)) {
      throw HandModelError(at + ": radius must be above 0 (metres)");
    }
    if (!names.insert(finger.name).second) {
      throw HandModelError(where + ": two fingers are named '" + finger.name + "'");
    }
    thumbs += finger.thumb ? 1 : 0;
    description.fingers.push_back(finger);
  }
  if (description.fingers.size() < 2 || description.fingers.size() > 5) {
    throw HandModelError(where + ": a hand has 2 to 5 fingers, this one " +
                         std::to_string(description.fingers.size()));
  }
  if (thumbs != 1) {
    throw HandModelError(where + ": exactly one finger must be the thumb (thumb: true), not " +
                         std::to_string(thumbs));
  }
  if (const YAML::Node pre = root["pre_grasp"]) {
    const std::string at = where + ", pre_grasp";
    only_keys(pre, {"opening", "open_pose"}, at);
    if (pre["opening"]) description.pre_grasp_opening = required<double>(pre, "opening", at);
    if (!(description.pre_grasp_opening >= 0.0 && description.pre_grasp_opening <= 1.0)) {
      throw HandModelError(at + ": opening must be in [0, 1]");
    }
    if (pre["open_pose"]) {
      description.open_pose = required<std::map<std::string, double>>(pre, "open_pose", at);
    }
  }
  return description;
}

}  // namespace graspga::hand
