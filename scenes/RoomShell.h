#pragma once
// Internal to scenes/ (the home generator): a room's shell, meaning floor,
// ceiling, the inside faces of its walls with doorways cut out, and door
// reveals. Only faces seen from inside are emitted (no wall backs, no outside).
#include "scenes/HomeGenerator.h"
#include "scenes/HomeMaterials.h"
#include "scenes/RoomMeshes.h"

namespace navbench::scenes {

/// Emits room `r`'s shell in `look`'s materials. Each door's reveal (jambs,
/// lintel underside, threshold) goes to the door's room_a.
void buildRoomShell(const HomeLayout& layout, const RoomLook& look, int r, RoomMeshes& meshes);

}  // namespace navbench::scenes
