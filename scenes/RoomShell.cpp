// Room shells for generated homes: floor and ceiling grids, wall strips
// around door openings and lintels, and the reveals through each doorway.
// Draws nothing from the rng: the shell follows from the plan and the look.
#include "scenes/RoomShell.h"

#include "scenes/RoomSides.h"

namespace navbench::scenes {

void buildRoomShell(const HomeLayout& layout, const RoomLook& look, int r, RoomMeshes& meshes) {
  using V3 = Eigen::Vector3f;
  using V2 = Eigen::Vector2f;
  const Room& room = layout.rooms[static_cast<size_t>(r)];
  const float H = layout.wall_height;
  meshes.horizontal(r, look.floor, room.footprint, 0.0f, 1.0f, 2.0f);
  meshes.horizontal(r, look.ceiling, room.footprint, H, -1.0f, 2.5f);
  for (const WallSide& s : roomSides(layout, r)) {
    const V3 n(s.inward.x(), 0, s.inward.y());
    float t = 0;
    for (const auto& [t0, t1] : doorSpans(layout, r, s)) {
      meshes.wall(r, look.wall, s.origin + t * s.along, s.origin + t0 * s.along, 0, H, n);
      meshes.wall(r, look.wall, s.origin + t0 * s.along, s.origin + t1 * s.along, 2.05f, H, n);  // lintel
      t = t1;
    }
    meshes.wall(r, look.wall, s.origin + t * s.along, s.origin + s.length * s.along, 0, H, n);
  }
  for (const Door& d : layout.doors) {
    if (d.room_a != r) continue;
    const FloorRect& o = d.opening;
    const float h = d.height;
    meshes.horizontal(r, look.floor, o, 0.0f, 1.0f, 10.0f);
    meshes.horizontal(r, look.wall, o, h, -1.0f, 10.0f);
    if (o.width() > o.depth()) {  // wall along x, opening spans x
      meshes.wall(r, look.wall, V2(o.x0, o.z0), V2(o.x0, o.z1), 0, h, V3(1, 0, 0));
      meshes.wall(r, look.wall, V2(o.x1, o.z0), V2(o.x1, o.z1), 0, h, V3(-1, 0, 0));
    } else {
      meshes.wall(r, look.wall, V2(o.x0, o.z0), V2(o.x1, o.z0), 0, h, V3(0, 0, 1));
      meshes.wall(r, look.wall, V2(o.x0, o.z1), V2(o.x1, o.z1), 0, h, V3(0, 0, -1));
    }
  }
}

}  // namespace navbench::scenes
