#pragma once
// Procedural furnished homes, deterministic from a seed. A home is a
// rectangular plan split into 3-10 rooms (living room, kitchen, bedrooms,
// bath, hall) joined by doorways 0.8-1.2 m wide, every room reachable and
// some plans with loops; walls 2.5-3 m with ceilings; furniture placed so
// 0.5 m wide corridors join every doorway of a room; paintings, posters and
// windows on the walls as landmarks. Frame: Y up, meters, floor at y = 0.
//
// Geometry is lean for a CPU rasteriser: only faces an agent can see (no box
// bottoms, no wall backs, no outside of the house), merged into one sim::Mesh
// per (room, material) so the renderer can cull a room by its bounds. Light is
// baked into per-vertex colours (per-room light colour, Lambert term and
// distance falloff); nothing is lit at run time.
//
// UV convention: v grows upwards on walls, v = 1 is the first (top) row of a
// texture image, as assimp hands glTF texture coordinates to OpenGL.
#include "sim/Scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace navbench::scenes {

/// Bumped whenever the same seed would give a different home; stored in each
/// home's sidecar so a scene set regenerates only stale homes.
inline constexpr int kHomeGeneratorVersion = 1;

enum class RoomKind { LivingRoom, Kitchen, Bedroom, Bath, Hall };

/// "living_room", "kitchen", "bedroom", "bath", "hall".
std::string roomKindName(RoomKind kind);

/// Axis-aligned rectangle on the floor plane: x in [x0, x1], z in [z0, z1] (meters).
struct FloorRect {
  float x0 = 0, z0 = 0, x1 = 0, z1 = 0;
  float width() const { return x1 - x0; }   ///< extent along x
  float depth() const { return z1 - z0; }   ///< extent along z
  float area() const { return width() * depth(); }
  bool contains(float x, float z) const { return x >= x0 && x <= x1 && z >= z0 && z <= z1; }
  bool overlaps(const FloorRect& o) const { return x0 < o.x1 && o.x0 < x1 && z0 < o.z1 && o.z0 < z1; }
};

struct Room {
  std::string name;        ///< e.g. "bedroom_2"
  RoomKind kind = RoomKind::Bedroom;
  FloorRect footprint;     ///< interior floor (inside the wall faces), meters
  Eigen::Vector3f free_position = Eigen::Vector3f::Zero();  ///< on the floor (y = 0), >= 0.3 m from obstacles and walls, reachable from every door
};

/// A doorway through the wall between two rooms.
struct Door {
  int room_a = -1, room_b = -1;  ///< indices into HomeLayout::rooms
  float width = 1.0f;            ///< clear width, meters (0.8-1.2)
  float height = 2.05f;          ///< clear height, meters
  FloorRect opening;             ///< the hole through the wall, seen from above
  bool loop_edge = false;        ///< added beyond the spanning tree: closes a cycle
};

/// A piece of furniture or other obstacle, as its footprint on the floor.
struct Obstacle {
  int room = -1;
  std::string kind;  ///< "sofa", "table", "bed", "shelf", "counter", "column", "plant", ...
  FloorRect footprint;
  float height = 0;  ///< top, meters above the floor
};

/// A flat landmark on a wall (painting, poster, window).
struct Decoration {
  int room = -1;
  std::string kind;
  Eigen::Vector3f center = Eigen::Vector3f::Zero();  ///< meters, world
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ(); ///< points into the room
  float width = 0, height = 0;
};

/// The plan of a generated home, for sidecars, tests and episode tools.
struct HomeLayout {
  uint64_t seed = 0;
  float wall_height = 2.7f;     ///< floor to ceiling, meters
  float wall_thickness = 0.1f;  ///< interior walls, meters
  FloorRect bounds;             ///< outer footprint (wall centre lines), meters
  std::vector<Room> rooms;
  std::vector<Door> doors;
  std::vector<Obstacle> obstacles;
  std::vector<Decoration> decorations;

  /// Sum of room floor areas, m^2.
  float floorArea() const;
  /// Room adjacency through doors: neighbours[i] lists rooms reachable from i
  /// through one door (a room pair joined by two doors appears twice).
  std::vector<std::vector<int>> doorGraph() const;
  /// True when the door graph has a cycle (more doors than rooms - 1).
  bool hasLoop() const;
};

/// A generated home: the renderable/collidable scene and its plan.
struct Home {
  sim::Scene scene;
  HomeLayout layout;
};

/// Generates the home for `seed` named `name` (scene.name). Same seed ->
/// identical scene and layout on every platform; seconds per home at most.
Home generateHome(uint64_t seed, const std::string& name = "home");

}  // namespace navbench::scenes
