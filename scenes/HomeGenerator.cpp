// generateHome() and the plan types' helpers. A home is built in stages, each
// in its own file: floor plan, materials, then per room the shell, furniture,
// wall decorations and baked light. All stages draw from one rng in this
// order, so the stage order below is part of what a seed means.
#include "scenes/HomeGenerator.h"

#include "scenes/BakedLight.h"
#include "scenes/FloorPlan.h"
#include "scenes/FurniturePlacement.h"
#include "scenes/HomeMaterials.h"
#include "scenes/RoomMeshes.h"
#include "scenes/RoomShell.h"
#include "core/SeededRng.h"
#include "scenes/WallDecorations.h"

namespace navbench::scenes {

std::string roomKindName(RoomKind kind) {
  switch (kind) {
    case RoomKind::LivingRoom: return "living_room";
    case RoomKind::Kitchen: return "kitchen";
    case RoomKind::Bedroom: return "bedroom";
    case RoomKind::Bath: return "bath";
    case RoomKind::Hall: return "hall";
  }
  return "unknown";
}

float HomeLayout::floorArea() const {
  float a = 0;
  for (const Room& r : rooms) a += r.footprint.area();
  return a;
}

std::vector<std::vector<int>> HomeLayout::doorGraph() const {
  std::vector<std::vector<int>> g(rooms.size());
  for (const Door& d : doors) {
    g[static_cast<size_t>(d.room_a)].push_back(d.room_b);
    g[static_cast<size_t>(d.room_b)].push_back(d.room_a);
  }
  return g;
}

bool HomeLayout::hasLoop() const { return !rooms.empty() && doors.size() >= rooms.size(); }

Home generateHome(uint64_t seed, const std::string& name) {
  SeededRng rng(seed);
  Home home;
  HomeLayout& layout = home.layout;
  sim::Scene& scene = home.scene;
  layout.seed = seed;
  planFloor(rng, layout);
  const HomeMaterials materials = makeHomeMaterials(rng, layout, scene);
  RoomMeshes meshes(layout, materials.uv_scale);
  for (size_t i = 0; i < layout.rooms.size(); ++i) {
    const int r = static_cast<int>(i);
    buildRoomShell(layout, materials.looks[i], r, meshes);
    furnishRoom(rng, materials.shared, r, layout, meshes);
    decorateRoom(rng, materials.shared, r, layout, meshes);
    bakeRoomLight(layout, materials.looks[i], r, meshes.room(r));
  }
  scene.name = name;
  scene.source = "generated";
  meshes.moveInto(scene);
  dropUnusedMaterials(scene);
  scene.validate();
  return home;
}

}  // namespace navbench::scenes
