#pragma once
/// @file
/// Hands by name or file (docs/hands.md): a bundled hand, or a hand description YAML with the
/// URDF it names beside it.

#include <memory>
#include <string>

#include "hand/model/hand_model.h"

namespace graspga {

/// The bundled hand of that name, or the hand of a description file (.yaml or .yml; its `urdf`
/// relative to the file's folder; the URDF's collision meshes relative to its own folder, read
/// with assimp and taken as their convex hulls).
/// @throws hand::HandModelError naming the hand or file: no such bundled hand or file, an
///         unreadable file, or what the description or URDF gets wrong.
std::shared_ptr<const hand::HandModel> load_hand(const std::string& name_or_path);

}  // namespace graspga
