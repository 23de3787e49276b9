#pragma once
// Internal to scenes/ (the home generator): light baked into vertex colours,
// since generated homes are drawn unlit by a CPU rasteriser.
#include "scenes/HomeGenerator.h"
#include "scenes/HomeMaterials.h"
#include "sim/Scene.h"

#include <map>

namespace navbench::scenes {

/// Sets the colour of every vertex in `meshes` (room `r`'s meshes, finished)
/// from one or two ceiling lights of `look`'s colour: ambient plus a Lambert
/// term with distance falloff.
void bakeRoomLight(const HomeLayout& layout, const RoomLook& look, int r, std::map<int, sim::Mesh>& meshes);

}  // namespace navbench::scenes
