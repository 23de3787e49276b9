// Furniture placement for generated homes: the per-room-kind furniture table
// and the one loop that walks it, plus the placement search (random wall
// spot or free-standing spot, no clashes, corridors kept open). The table's
// row order is the order of rng draws, so it is part of every home's seed.
#include "scenes/FurniturePlacement.h"

#include "scenes/FurniturePieces.h"
#include "scenes/HomeDimensions.h"
#include "scenes/RoomGrid.h"
#include "scenes/RoomSides.h"
#include "core/Error.h"

#include <algorithm>
#include <vector>

namespace navbench::scenes {
namespace {

using V3 = Eigen::Vector3f;
using V2 = Eigen::Vector2f;

/// Which FurniturePieces builder a rule uses.
enum class Shape { Sofa, Table, Shelf, TvStand, Plant, Column, Counter, Cabinet, Bed };

/// One piece a room kind may get. For each room, rules of its kind are tried
/// in table order: the area test, then the chance (drawn only when < 1), then
/// the width (drawn only when w_min < w_max), then the piece's own details,
/// then the placement search.
struct FurnitureRule {
  RoomKind room;
  const char* kind;                  ///< Obstacle::kind
  Shape shape;
  bool against_wall;                 ///< else free-standing, 0.55 m from the walls
  float w_min, w_max;                ///< width along the wall, meters, snapped to 5 cm when drawn
  float depth, height;               ///< meters; Table, Counter and Cabinet only (other shapes size themselves)
  int SharedMaterials::*material;    ///< Cabinet only
  double chance;                     ///< probability the piece is tried at all
  float min_area;                    ///< only in rooms with more floor than this, m^2
  bool fit_room;                     ///< width capped at the room's longer side - 0.4 m
};

constexpr auto kNone = static_cast<int SharedMaterials::*>(nullptr);
constexpr auto kWood = &SharedMaterials::wood;
constexpr auto kWhite = &SharedMaterials::white;
constexpr bool kWall = true, kFree = false;

// clang-format off
constexpr FurnitureRule kFurniture[] = {
  // room                kind            shape            wall    width         depth  height material chance  >m^2   fit
  {RoomKind::LivingRoom, "sofa",         Shape::Sofa,     kWall, 1.6f,  2.2f,  0,     0,     kNone,  1.0,    0,     false},
  {RoomKind::LivingRoom, "coffee_table", Shape::Table,    kFree, 0.9f,  1.2f,  0.55f, 0.45f, kNone,  1.0,    0,     false},
  {RoomKind::LivingRoom, "shelf",        Shape::Shelf,    kWall, 0.8f,  1.6f,  0,     0,     kNone,  1.0,    0,     false},
  {RoomKind::LivingRoom, "tv_stand",     Shape::TvStand,  kWall, 1.0f,  1.6f,  0,     0,     kNone,  1.0,    0,     false},
  {RoomKind::LivingRoom, "plant",        Shape::Plant,    kWall, 0.45f, 0.7f,  0,     0,     kNone,  1.0,    0,     false},
  {RoomKind::LivingRoom, "column",       Shape::Column,   kFree, 0.25f, 0.4f,  0,     0,     kNone,  0.6,    16,    false},
  {RoomKind::LivingRoom, "dining_table", Shape::Table,    kFree, 1.2f,  1.6f,  0.85f, 0.75f, kNone,  1.0,    22,    false},

  {RoomKind::Kitchen,    "counter",      Shape::Counter,  kWall, 1.8f,  3.0f,  0.6f,  0.9f,  kNone,  1.0,    0,     true},
  {RoomKind::Kitchen,    "counter",      Shape::Counter,  kWall, 1.0f,  1.8f,  0.6f,  0.9f,  kNone,  0.6,    0,     false},
  {RoomKind::Kitchen,    "dining_table", Shape::Table,    kFree, 1.0f,  1.5f,  0.8f,  0.75f, kNone,  1.0,    0,     false},
  {RoomKind::Kitchen,    "fridge",       Shape::Cabinet,  kWall, 0.7f,  0.7f,  0.65f, 1.85f, kWhite, 1.0,    0,     false},
  {RoomKind::Kitchen,    "plant",        Shape::Plant,    kWall, 0.45f, 0.7f,  0,     0,     kNone,  0.5,    0,     false},

  {RoomKind::Bedroom,    "bed",          Shape::Bed,      kWall, 1.2f,  1.8f,  0,     0,     kNone,  1.0,    0,     false},
  {RoomKind::Bedroom,    "nightstand",   Shape::Cabinet,  kWall, 0.45f, 0.45f, 0.4f,  0.55f, kWood,  0.7,    0,     false},
  {RoomKind::Bedroom,    "wardrobe",     Shape::Cabinet,  kWall, 1.0f,  1.6f,  0.6f,  2.0f,  kWood,  1.0,    0,     false},
  {RoomKind::Bedroom,    "shelf",        Shape::Shelf,    kWall, 0.8f,  1.6f,  0,     0,     kNone,  0.5,    0,     false},
  {RoomKind::Bedroom,    "desk",         Shape::Table,    kWall, 1.0f,  1.3f,  0.6f,  0.75f, kNone,  0.5,    0,     false},
  {RoomKind::Bedroom,    "plant",        Shape::Plant,    kWall, 0.45f, 0.7f,  0,     0,     kNone,  0.5,    0,     false},

  {RoomKind::Bath,       "bathtub",      Shape::Cabinet,  kWall, 1.6f,  1.6f,  0.75f, 0.55f, kWhite, 1.0,    0,     false},
  {RoomKind::Bath,       "counter",      Shape::Counter,  kWall, 0.8f,  1.2f,  0.5f,  0.85f, kNone,  1.0,    0,     false},
  {RoomKind::Bath,       "plant",        Shape::Plant,    kWall, 0.45f, 0.7f,  0,     0,     kNone,  0.4,    0,     false},

  {RoomKind::Hall,       "shelf",        Shape::Shelf,    kWall, 0.8f,  1.6f,  0,     0,     kNone,  0.7,    0,     false},
  {RoomKind::Hall,       "plant",        Shape::Plant,    kWall, 0.45f, 0.7f,  0,     0,     kNone,  0.6,    0,     false},
  {RoomKind::Hall,       "bench",        Shape::Cabinet,  kWall, 0.8f,  1.2f,  0.4f,  0.45f, kWood,  0.4,    0,     false},
  {RoomKind::Hall,       "column",       Shape::Column,   kFree, 0.25f, 0.4f,  0,     0,     kNone,  0.4,    12,    false},
};
// clang-format on

/// Builds `rule`'s piece for `room`, drawing its width and then its details.
FurniturePiece makePiece(const FurnitureRule& rule, SeededRng& rng, const SharedMaterials& mat, const Room& room,
                         float wall_height) {
  float w = rule.w_min < rule.w_max ? snapToGrid(rng.uniform(rule.w_min, rule.w_max)) : rule.w_min;
  if (rule.fit_room) w = std::min(w, std::max(room.footprint.width(), room.footprint.depth()) - 0.4f);
  switch (rule.shape) {
    case Shape::Sofa: return sofaPiece(rng, mat, w);
    case Shape::Table: return tablePiece(mat, w, rule.depth, rule.height);
    case Shape::Shelf: return shelfPiece(rng, mat, w);
    case Shape::TvStand: return tvStandPiece(mat, w);
    case Shape::Plant: return plantPiece(rng, mat, w);
    case Shape::Column: return columnPiece(mat, w, wall_height);
    case Shape::Counter: return counterPiece(rng, mat, w, rule.depth, rule.height);
    case Shape::Cabinet: return cabinetPiece(w, rule.depth, rule.height, mat.*rule.material);
    case Shape::Bed: return bedPiece(mat, w);
  }
  NAVBENCH_ASSERT(false);
  return {};
}

/// Where a piece stands: world = origin + a * along + b * inward.
struct Frame {
  V2 origin, along, inward;
  V2 map(float a, float b) const { return origin + a * along + b * inward; }
};

/// What furniture must leave clear in one room.
struct DoorClearance {
  std::vector<FloorRect> keepout;  ///< a 0.9 m deep apron in front of each doorway
  std::vector<FloorRect> gaps;     ///< the doorways, opened through the grid border
  std::vector<V2> anchors;         ///< points just inside each door that corridors must keep joined
};

DoorClearance doorClearance(const HomeLayout& layout, int r) {
  DoorClearance c;
  for (const WallSide& s : roomSides(layout, r)) {
    for (const auto& [t0, t1] : doorSpans(layout, r, s)) {
      const V2 a = s.origin + (t0 - 0.2f) * s.along, b = s.origin + (t1 + 0.2f) * s.along + 0.9f * s.inward;
      c.keepout.push_back({std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()), std::max(a.y(), b.y())});
      const V2 g0 = s.origin + t0 * s.along - 0.2f * s.inward, g1 = s.origin + t1 * s.along;
      c.gaps.push_back({std::min(g0.x(), g1.x()), std::min(g0.y(), g1.y()), std::max(g0.x(), g1.x()), std::max(g0.y(), g1.y())});
      c.anchors.push_back(s.origin + 0.5f * (t0 + t1) * s.along + 0.3f * s.inward);
    }
  }
  return c;
}

/// Places pieces in one room.
class Placer {
 public:
  Placer(SeededRng& rng, HomeLayout& layout, RoomMeshes& meshes, int r, RoomGrid& grid, const DoorClearance& doors)
      : rng_(rng), layout_(layout), meshes_(meshes), r_(r), grid_(grid), doors_(doors) {}

  /// Tries to place `p` against a random wall (or free-standing); true when placed.
  bool place(const char* kind, const FurniturePiece& p, bool against_wall) {
    const Room& room = layout_.rooms[static_cast<size_t>(r_)];
    const auto ss = roomSides(layout_, r_);
    for (int attempt = 0; attempt < 14; ++attempt) {
      Frame fr;
      if (against_wall) {
        const WallSide& s = ss[static_cast<size_t>(rng_.range(0, 3))];
        if (p.w > s.length - 0.1f) continue;
        const float t = snapToGrid(rng_.uniform(0.0f, s.length - p.w));
        fr = {s.origin + t * s.along, s.along, s.inward};
      } else {
        const bool turn = rng_.chance(0.5);
        const float w = turn ? p.d : p.w, d = turn ? p.w : p.d;
        const float m = 0.55f;  // free-standing pieces keep a corridor to the walls
        if (room.footprint.width() < w + 2 * m || room.footprint.depth() < d + 2 * m) continue;
        const float x = snapToGrid(rng_.uniform(room.footprint.x0 + m, room.footprint.x1 - m - w));
        const float z = snapToGrid(rng_.uniform(room.footprint.z0 + m, room.footprint.z1 - m - d));
        fr = turn ? Frame{V2(x, z), V2(0, 1), V2(1, 0)} : Frame{V2(x, z), V2(1, 0), V2(0, 1)};
      }
      const V2 c0 = fr.map(0, 0), c1 = fr.map(p.w, p.d);
      const FloorRect foot{std::min(c0.x(), c1.x()), std::min(c0.y(), c1.y()), std::max(c0.x(), c1.x()), std::max(c0.y(), c1.y())};
      if (foot.x0 < room.footprint.x0 - 1e-3f || foot.z0 < room.footprint.z0 - 1e-3f || foot.x1 > room.footprint.x1 + 1e-3f ||
          foot.z1 > room.footprint.z1 + 1e-3f)
        continue;
      bool clash = false;
      for (const FloorRect& k : doors_.keepout) clash |= foot.overlaps(k);
      for (const Obstacle& o : layout_.obstacles) {
        if (o.room != r_) continue;
        const FloorRect g{o.footprint.x0 - 0.1f, o.footprint.z0 - 0.1f, o.footprint.x1 + 0.1f, o.footprint.z1 + 0.1f};
        clash |= foot.overlaps(g);
      }
      if (clash) continue;
      const std::vector<cv::Point> reach = grid_.reachable(&foot, doors_.anchors);
      if (reach.empty() || reach.size() < 0.35 * grid_.cells()) continue;
      grid_.block(foot);
      float top = 0;
      for (const FurniturePart& part : p.parts) {
        const V2 a = fr.map(part.a0, part.b0), b = fr.map(part.a1, part.b1);
        meshes_.box(r_, part.material, V3(std::min(a.x(), b.x()), part.y0, std::min(a.y(), b.y())),
                    V3(std::max(a.x(), b.x()), part.y1, std::max(a.y(), b.y())), part.skip_top);
        top = std::max(top, part.y1);
      }
      layout_.obstacles.push_back({r_, kind, foot, top});
      return true;
    }
    return false;
  }

 private:
  SeededRng& rng_;
  HomeLayout& layout_;
  RoomMeshes& meshes_;
  int r_;
  RoomGrid& grid_;
  const DoorClearance& doors_;
};

}  // namespace

void furnishRoom(SeededRng& rng, const SharedMaterials& mat, int r, HomeLayout& layout, RoomMeshes& meshes) {
  Room& room = layout.rooms[static_cast<size_t>(r)];
  const DoorClearance doors = doorClearance(layout, r);
  RoomGrid grid(room.footprint, doors.gaps);
  Placer placer(rng, layout, meshes, r, grid, doors);
  const float area = room.footprint.area();
  for (const FurnitureRule& rule : kFurniture) {
    if (rule.room != room.kind || !(area > rule.min_area)) continue;
    if (rule.chance < 1.0 && !rng.chance(rule.chance)) continue;
    placer.place(rule.kind, makePiece(rule, rng, mat, room, layout.wall_height), rule.against_wall);
  }
  // The free standing position: the reachable cell farthest from anything.
  cv::Mat clear;
  const std::vector<cv::Point> reach = grid.reachable(nullptr, doors.anchors, &clear);
  NAVBENCH_ASSERT(!reach.empty());
  cv::Point best = reach.front();
  for (const cv::Point& p : reach) {
    if (clear.at<float>(p) > clear.at<float>(best) + 1e-6f) best = p;
  }
  const V2 c = grid.center(best);
  room.free_position = V3(c.x(), 0.0f, c.y());
}

}  // namespace navbench::scenes
