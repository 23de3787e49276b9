#pragma once
// Loads any mesh assimp reads (.glb, .gltf, .obj, .ply, ...) as a navbench
// Scene in Habitat's frame (Y up, meters), textures included.
#include "sim/Scene.h"

#include <string>

namespace navbench::scenes {

/// Which axis points up in the file. Gibson/Matterport .glb and Habitat's test
/// scenes are Z up; glTF and most game assets are Y up.
enum class UpAxis { Y, Z };

/// Parses "y" / "z" (case-insensitive); throws navbench::Error otherwise.
UpAxis parseUpAxis(const std::string& text);

/// Loads `path`, bakes node transforms, converts Z-up files to Y-up with
/// (x, y, z) -> (x, z, -y), decodes embedded and external textures, and
/// validates the result. Throws navbench::Error naming the file for a missing,
/// empty or corrupt file, or for non-finite vertices.
sim::Scene loadScene(const std::string& path, UpAxis up = UpAxis::Y);

}  // namespace navbench::scenes
