#pragma once
// Small hand-built scenes prepared for episode generation and the follower:
// mesh, collision world, navigable space and geodesic, built once per test
// binary (they are immutable and shared).
#include "episodes/EpisodeGenerator.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "sim/CollisionWorld.h"
#include "support/TestScenes.h"

#include <memory>
#include <string>
#include <vector>

namespace navbench::testing {

/// Prepares a scene; `nav_scene` (optional) is the geometry the navigable map
/// is built from, when it should differ from what the body collides with.
inline episodes::GeneratorScene prepareScene(const std::string& id, sim::Scene scene,
                                             const sim::Scene* nav_scene = nullptr) {
  episodes::GeneratorScene g;
  g.scene_id = id;
  g.scene = share(std::move(scene));
  g.collision = std::make_shared<const sim::CollisionWorld>(*g.scene);
  auto space = nav::NavigableSpace::build(nav_scene ? *nav_scene : *g.scene);
  g.geodesic = std::make_shared<const nav::Geodesic>(space);
  return g;
}

/// Two rooms joined by a 1 m doorway (8 x 6 m overall) and an open 10 x 6 m
/// hall with two pillars: between them every split of the quick preset can
/// be filled (straight paths of 5-10 m in the hall, detours through the door
/// and around the pillars).
inline const std::vector<episodes::GeneratorScene>& generatorScenes() {
  static const std::vector<episodes::GeneratorScene> scenes = [] {
    std::vector<episodes::GeneratorScene> out;
    out.push_back(prepareScene("rooms.glb", twoRoomsWithDoor(1.0f)));
    sim::Scene hall = boxRoom(0.0f, 0.0f, 10.0f, 6.0f);
    addObstacle(hall, 3.0f, 2.0f, 3.6f, 2.6f);
    addObstacle(hall, 6.5f, 3.4f, 7.1f, 4.0f);
    out.push_back(prepareScene("hall.glb", std::move(hall)));
    return out;
  }();
  return scenes;
}

}  // namespace navbench::testing
