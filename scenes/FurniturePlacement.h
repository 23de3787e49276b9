#pragma once
// Internal to scenes/ (the home generator): furnishing one room. Which pieces
// each room kind gets is a table of rules; pieces go against a wall or free
// standing only where a 0.5 m corridor still joins every doorway.
#include "scenes/HomeGenerator.h"
#include "scenes/HomeMaterials.h"
#include "scenes/RoomMeshes.h"
#include "core/SeededRng.h"

namespace navbench::scenes {

/// Places room `r`'s furniture (appending to layout.obstacles and emitting
/// its boxes into `meshes`) and sets the room's free_position: the reachable
/// spot farthest from anything.
void furnishRoom(SeededRng& rng, const SharedMaterials& mat, int r, HomeLayout& layout, RoomMeshes& meshes);

}  // namespace navbench::scenes
