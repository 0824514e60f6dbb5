#pragma once
/// @file
/// The hands graspga ships (docs/hands.md, "Bundled hands"), embedded when it is built from
/// hand/data/: loading one reads no file at run time.

#include <string>
#include <vector>

#include "hand/model/hand_model.h"

namespace graspga::hand {

/// "allegro4" (4 fingers, 16 joints, after the Allegro hand) and "barrett3" (3 fingers, 8 joints,
/// after the Barrett BH8).
std::vector<std::string> bundled_hand_names();

/// The bundled hand of that name, built once and shared.
/// @throws HandModelError "no bundled hand 'x' (allegro4 or barrett3)".
const HandModel& bundled_hand(const std::string& name);

}  // namespace graspga::hand
