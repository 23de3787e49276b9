#pragma once
// Writes a sim::Scene as binary glTF 2.0 (.glb) with its textures embedded as
// PNG, through assimp's "glb2" exporter. One glTF node + mesh per sim::Mesh
// (names kept), one glTF material per sim::Material (base colour factor +
// base colour texture), per-vertex colours as COLOR_0. The output is
// deterministic: the same Scene gives byte-identical bytes.
#include "sim/Scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace navbench::scenes {

/// Encodes `scene` as .glb bytes. Throws navbench::Error when the scene is
/// invalid (see sim::Scene::validate) or the exporter fails.
std::vector<uint8_t> encodeGlb(const sim::Scene& scene);

/// Writes `scene` to `path` as .glb (via a temporary file renamed into place,
/// so a killed run never leaves a half-written scene). Throws navbench::Error
/// naming the path when it cannot be written.
void writeGlb(const sim::Scene& scene, const std::string& path);

}  // namespace navbench::scenes
