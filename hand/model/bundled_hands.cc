// The embedded hands: their descriptions and URDFs come from the generated bundled_hand_data.cc.
#include "hand/model/bundled_hands.h"

#include <map>
#include <memory>
#include <mutex>

namespace graspga::hand {

/// One embedded hand's files (bundled_hand_data.cc, generated from hand/data/).
struct EmbeddedHand {
  const char* name;
  const char* description_yaml;
  const char* urdf;
};
extern const EmbeddedHand kEmbeddedHands[];
extern const int kEmbeddedHandCount;

std::vector<std::string> bundled_hand_names() {
  std::vector<std::string> names;
  for (int i = 0; i < kEmbeddedHandCount; ++i) names.emplace_back(kEmbeddedHands[i].name);
  return names;
}

const HandModel& bundled_hand(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<HandModel>> built;
  const std::lock_guard<std::mutex> lock(mutex);
  if (auto found = built.find(name); found != built.end()) return *found->second;
  for (int i = 0; i < kEmbeddedHandCount; ++i) {
    if (name == kEmbeddedHands[i].name) {
      auto model = std::make_unique<HandModel>(
          kEmbeddedHands[i].urdf, parse_hand_description(kEmbeddedHands[i].description_yaml));
      return *built.emplace(name, std::move(model)).first->second;
    }
  }
  std::string known;
  for (const std::string& candidate : bundled_hand_names()) {
    known += (known.empty() ? "" : " or ") + candidate;
  }
  throw HandModelError("no bundled hand '" + name + "' (" + known + ")");
}

}  // namespace graspga::hand
