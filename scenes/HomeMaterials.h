#pragma once
// Internal to scenes/ (the home generator): the textures and materials of a
// home. One stage makes them all up front, so every room, piece and landmark
// refers to them by index and the rng draws for them happen in one place.
#include "scenes/HomeGenerator.h"
#include "core/SeededRng.h"
#include "sim/Scene.h"

#include <Eigen/Core>

#include <vector>

namespace navbench::scenes {

/// Materials shared by every room (furniture, frames, landmarks), as
/// indices into sim::Scene::materials.
struct SharedMaterials {
  int wood = -1, dark_wood = -1, fabric_a = -1, fabric_b = -1, counter_top = -1, foliage = -1, pot = -1, column = -1,
      white = -1, screen = -1, window = -1;
  std::vector<int> paintings, posters;
};

/// One room's own surfaces and the colour of its baked light.
struct RoomLook {
  int floor = -1, wall = -1, ceiling = -1;  ///< indices into sim::Scene::materials
  Eigen::Vector3f light_color = Eigen::Vector3f::Ones();
  float intensity = 1.0f;
};

/// Everything makeHomeMaterials() decides besides the scene's own lists.
struct HomeMaterials {
  SharedMaterials shared;
  std::vector<RoomLook> looks;  ///< one per HomeLayout::rooms entry
  std::vector<float> uv_scale;  ///< per material: texture repeats per meter
};

/// Appends the home's textures and materials to `scene` (which must have
/// none yet) and picks each room's floor, wall, ceiling and light from `rng`.
HomeMaterials makeHomeMaterials(SeededRng& rng, const HomeLayout& layout, sim::Scene& scene);

/// Drops materials no mesh of `scene` uses and textures no material uses (a
/// small home may have no window, say), so files hold only what is drawn.
void dropUnusedMaterials(sim::Scene& scene);

}  // namespace navbench::scenes
