#pragma once
// Internal to scenes/ (the home generator): landmarks on a room's walls,
// meaning windows on outer walls plus one to three paintings or posters, hung
// clear of doorways and of tall furniture standing near the wall.
#include "scenes/HomeGenerator.h"
#include "scenes/HomeMaterials.h"
#include "scenes/RoomMeshes.h"
#include "core/SeededRng.h"

namespace navbench::scenes {

/// Hangs room `r`'s decorations (appending to layout.decorations and
/// emitting their quads into `meshes`); run after the room is furnished.
void decorateRoom(SeededRng& rng, const SharedMaterials& mat, int r, HomeLayout& layout, RoomMeshes& meshes);

}  // namespace navbench::scenes
