// Mesh files through assimp into the scene model and its collision world.
// Input: one byte (bits 0-1: .glb, .obj, .ply or .gltf; bit 2: Z up), then the file.
#include "fuzz/FuzzSupport.h"
#include "scenes/MeshLoader.h"
#include "sim/CollisionWorld.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace navbench;
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".glb", ".obj", ".ply", ".gltf"};
  const std::filesystem::path file = fuzz::scratchDir() / (std::string("mesh") + kExtensions[data[0] & 3]);
  fuzz::writeBytes(file, data + 1, size - 1);
  fuzz::refuseOnlyWithNavbenchError([&] {
    const sim::Scene scene = scenes::loadScene(file.string(), data[0] & 4 ? scenes::UpAxis::Z : scenes::UpAxis::Y);
    const sim::CollisionWorld world(scene);
  });
  return 0;
}
