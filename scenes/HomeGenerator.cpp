#include "scenes/HomeGenerator.h"

#include "core/SeededRng.h"
#include "scenes/Textures.h"
#include "core/Error.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <tuple>
#include <map>
#include <numeric>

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

namespace {

using V3 = Eigen::Vector3f;
using V2 = Eigen::Vector2f;

constexpr float kHalfWall = 0.05f;     // interior walls are 0.1 m thick
constexpr float kGrid = 0.05f;         // furniture clearance grid, meters
constexpr float kCorridor = 0.25f;     // required clearance: 0.5 m wide corridors
constexpr float kMinRoomSide = 2.2f;   // wall centre line to centre line
constexpr float kDoorMargin = 0.25f;   // door edge to the end of the shared wall

float snap(float v) { return std::round(v * 20.0f) / 20.0f; }  // 5 cm grid

/// Splits a length into k parts each >= min_len, random proportions; returns k+1 cuts.
std::vector<float> splitLength(SeededRng& rng, float begin, float end, int k, float min_len) {
  std::vector<float> w(static_cast<size_t>(k));
  for (float& x : w) x = rng.uniform(1.0f, 2.0f);
  const float total = std::accumulate(w.begin(), w.end(), 0.0f);
  const float spare = (end - begin) - k * min_len;
  std::vector<float> cuts{begin};
  float at = begin;
  for (int i = 0; i < k - 1; ++i) {
    at += min_len + spare * w[static_cast<size_t>(i)] / total;
    cuts.push_back(snap(at));
  }
  cuts.push_back(end);
  return cuts;
}

/// A box in a piece's local frame: a along the wall, b away from it, y up.
struct Part {
  float a0, a1, b0, b1, y0, y1;
  int material;
  bool skip_top = false;  // top hidden (under a table top, against the ceiling, ...)
};

/// Where a piece stands: world = origin + a * along + b * inward.
struct Frame {
  V2 origin, along, inward;
  V2 map(float a, float b) const { return origin + a * along + b * inward; }
};

/// One side of a room: its line, direction and inward normal.
struct Side {
  V2 origin, along, inward;
  float length;
  bool exterior;
};

class Generator {
 public:
  Generator(uint64_t seed, std::string name) : rng_(seed), name_(std::move(name)) { layout_.seed = seed; }

  Home run() {
    planRooms();
    assignKinds();
    planDoors();
    makeMaterials();
    room_meshes_.resize(layout_.rooms.size());
    for (size_t r = 0; r < layout_.rooms.size(); ++r) {
      buildShell(static_cast<int>(r));
      furnish(static_cast<int>(r));
      decorate(static_cast<int>(r));
      bakeLight(static_cast<int>(r));
    }
    Home home;
    scene_.name = name_;
    scene_.source = "generated";
    for (size_t r = 0; r < room_meshes_.size(); ++r) {
      for (auto& [mat, mesh] : room_meshes_[r]) {
        if (mesh.indices.empty()) continue;
        mesh.name = layout_.rooms[r].name + "/" + scene_.materials[static_cast<size_t>(mat)].name;
        mesh.material = mat;
        scene_.meshes.push_back(std::move(mesh));
      }
    }
    compact();
    scene_.validate();
    home.scene = std::move(scene_);
    home.layout = std::move(layout_);
    return home;
  }

 private:
  /// Drops materials no mesh uses and textures no material uses (a small
  /// home may have no window, say), so files hold only what is drawn.
  void compact() {
    std::vector<int> mat_map(scene_.materials.size(), -1), tex_map(scene_.textures.size(), -1);
    for (const auto& m : scene_.meshes) mat_map[static_cast<size_t>(m.material)] = 0;
    std::vector<sim::Material> mats;
    for (size_t i = 0; i < scene_.materials.size(); ++i) {
      if (mat_map[i] < 0) continue;
      mat_map[i] = static_cast<int>(mats.size());
      mats.push_back(scene_.materials[i]);
      tex_map[static_cast<size_t>(mats.back().texture)] = 0;
    }
    std::vector<sim::Texture> texs;
    for (size_t i = 0; i < scene_.textures.size(); ++i) {
      if (tex_map[i] < 0) continue;
      tex_map[i] = static_cast<int>(texs.size());
      texs.push_back(std::move(scene_.textures[i]));
    }
    for (auto& m : mats) m.texture = tex_map[static_cast<size_t>(m.texture)];
    for (auto& m : scene_.meshes) m.material = mat_map[static_cast<size_t>(m.material)];
    scene_.materials = std::move(mats);
    scene_.textures = std::move(texs);
  }

  // ---------------------------------------------------------------- plan
  void planRooms() {
    const float area = rng_.uniform(45.0f, 190.0f);
    const float aspect = rng_.uniform(1.25f, 2.6f);
    float W = snap(std::sqrt(area * aspect));
    float D = snap(area / W);
    D = std::max(D, 2.0f * kMinRoomSide + 0.3f);
    const int n_target = std::clamp(static_cast<int>(std::lround(area / 17.0f)) + rng_.range(-1, 1), 3, 10);
    layout_.wall_height = snap(rng_.uniform(2.5f, 3.0f));

    std::vector<FloorRect> cells;
    hall_cell_ = -1;
    const bool spine = D >= 2 * 2.4f + 1.2f && n_target >= 4 && rng_.chance(0.65);
    if (spine) {
      const float hw = snap(rng_.uniform(1.2f, 1.6f));
      const bool end_room = W >= 9.0f && rng_.chance(0.5);
      const float e = end_room ? snap(rng_.uniform(2.6f, 4.0f)) : 0.0f;
      const float L = W - e;
      float zc = snap(rng_.uniform(0.38f, 0.62f) * (D - hw));
      zc = std::clamp(zc, 2.4f, D - hw - 2.4f);
      hall_cell_ = 0;
      cells.push_back({0, zc, L, zc + hw});
      const int k = n_target - 1 - (end_room ? 1 : 0);
      const int max_side = std::max(1, static_cast<int>(L / 2.4f));
      int ka = std::clamp((k + rng_.range(0, 1)) / 2, 1, max_side);
      int kb = std::clamp(k - ka, 1, max_side);
      for (auto [kk, z0, z1] : {std::tuple<int, float, float>{ka, 0.0f, zc}, {kb, zc + hw, D}}) {
        const std::vector<float> cuts = splitLength(rng_, 0.0f, L, kk, 2.4f);
        for (size_t i = 0; i + 1 < cuts.size(); ++i) cells.push_back({cuts[i], z0, cuts[i + 1], z1});
      }
      if (end_room) cells.push_back({L, 0, W, D});
    } else {
      cells.push_back({0, 0, W, D});
      while (static_cast<int>(cells.size()) < n_target) {
        int best = -1;
        for (size_t i = 0; i < cells.size(); ++i) {
          const float longer = std::max(cells[i].width(), cells[i].depth());
          if (longer < 2 * kMinRoomSide + 0.2f) continue;
          if (best < 0 || cells[i].area() > cells[static_cast<size_t>(best)].area()) best = static_cast<int>(i);
        }
        if (best < 0) break;
        const FloorRect c = cells[static_cast<size_t>(best)];
        const bool along_x = c.width() >= c.depth();
        const float len = along_x ? c.width() : c.depth();
        float cut = snap(rng_.uniform(0.36f, 0.64f) * len);
        cut = std::clamp(cut, kMinRoomSide, len - kMinRoomSide);
        FloorRect a = c, b = c;
        if (along_x) { a.x1 = c.x0 + cut; b.x0 = a.x1; } else { a.z1 = c.z0 + cut; b.z0 = a.z1; }
        cells[static_cast<size_t>(best)] = a;
        cells.push_back(b);
      }
    }
    // Half the homes run along z instead of x.
    if (rng_.chance(0.5)) {
      for (FloorRect& c : cells) c = {c.z0, c.x0, c.z1, c.x1};
      std::swap(W, D);
    }
    cells_ = cells;
    layout_.bounds = {0, 0, W, D};
  }

  void assignKinds() {
    const size_t n = cells_.size();
    std::vector<RoomKind> kind(n, RoomKind::Bedroom);
    std::vector<int> order;
    for (size_t i = 0; i < n; ++i) {
      if (static_cast<int>(i) == hall_cell_) kind[i] = RoomKind::Hall;
      else order.push_back(static_cast<int>(i));
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return cells_[static_cast<size_t>(a)].area() > cells_[static_cast<size_t>(b)].area(); });
    const size_t m = order.size();
    if (m >= 1) kind[static_cast<size_t>(order[0])] = RoomKind::LivingRoom;
    if (m >= 2) kind[static_cast<size_t>(order[1])] = RoomKind::Kitchen;
    if (m >= 3) kind[static_cast<size_t>(order[m - 1])] = RoomKind::Bath;
    if (m >= 7) kind[static_cast<size_t>(order[m - 2])] = RoomKind::Bath;
    for (size_t i = 0; i < n; ++i) {
      const FloorRect& c = cells_[i];
      const float lo = std::min(c.width(), c.depth()), hi = std::max(c.width(), c.depth());
      if (kind[i] == RoomKind::Bedroom && lo < 2.5f && hi / lo > 2.0f) kind[i] = RoomKind::Hall;
    }
    std::map<RoomKind, int> count;
    for (size_t i = 0; i < n; ++i) {
      Room room;
      room.kind = kind[i];
      room.name = fmt::format("{}_{}", roomKindName(kind[i]), count[kind[i]]++);
      const FloorRect& c = cells_[i];
      room.footprint = {c.x0 + kHalfWall, c.z0 + kHalfWall, c.x1 - kHalfWall, c.z1 - kHalfWall};
      layout_.rooms.push_back(room);
    }
  }

  void planDoors() {
    struct Edge { int a, b; bool wall_x; float line, lo, hi; };  // wall_x: wall at x = line
    std::vector<Edge> edges;
    const float eps = 1e-3f;
    for (size_t i = 0; i < cells_.size(); ++i) {
      for (size_t j = i + 1; j < cells_.size(); ++j) {
        const FloorRect &p = cells_[i], &q = cells_[j];
        auto add = [&](bool wall_x, float line, float lo, float hi) {
          if (hi - lo >= 0.8f + 2 * kDoorMargin + 0.2f) edges.push_back({static_cast<int>(i), static_cast<int>(j), wall_x, line, lo, hi});
        };
        if (std::fabs(p.x1 - q.x0) < eps || std::fabs(q.x1 - p.x0) < eps) {
          add(true, std::fabs(p.x1 - q.x0) < eps ? p.x1 : p.x0, std::max(p.z0, q.z0), std::min(p.z1, q.z1));
        } else if (std::fabs(p.z1 - q.z0) < eps || std::fabs(q.z1 - p.z0) < eps) {
          add(false, std::fabs(p.z1 - q.z0) < eps ? p.z1 : p.z0, std::max(p.x0, q.x0), std::min(p.x1, q.x1));
        }
      }
    }
    // Fisher-Yates with our own rng, then halls first and baths last so the
    // spanning tree runs through corridors and baths stay leaves.
    for (size_t i = edges.size(); i > 1; --i) std::swap(edges[i - 1], edges[static_cast<size_t>(rng_.range(0, static_cast<int>(i) - 1))]);
    auto rank = [&](const Edge& e) {
      const RoomKind a = layout_.rooms[static_cast<size_t>(e.a)].kind, b = layout_.rooms[static_cast<size_t>(e.b)].kind;
      if (a == RoomKind::Hall || b == RoomKind::Hall) return 0;
      if (a == RoomKind::Bath || b == RoomKind::Bath) return 2;
      return 1;
    };
    std::stable_sort(edges.begin(), edges.end(), [&](const Edge& x, const Edge& y) { return rank(x) < rank(y); });

    std::vector<int> parent(cells_.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) { return parent[static_cast<size_t>(x)] == x ? x : parent[static_cast<size_t>(x)] = find(parent[static_cast<size_t>(x)]); };
    std::vector<bool> used(edges.size(), false);
    std::vector<int> bath_doors(cells_.size(), 0);
    for (size_t k = 0; k < edges.size(); ++k) {
      const int ra = find(edges[k].a), rb = find(edges[k].b);
      if (ra == rb) continue;
      parent[static_cast<size_t>(ra)] = rb;
      used[k] = true;
      addDoor(edges[k].a, edges[k].b, edges[k].wall_x, edges[k].line, edges[k].lo, edges[k].hi, false);
    }
    for (size_t i = 0; i < cells_.size(); ++i) {
      if (find(static_cast<int>(i)) != find(0)) fail("internal: home {} has an unreachable room", layout_.seed);
    }
    // Extra doors close cycles (never into a bath).
    int loops = rng_.chance(0.8) ? rng_.range(1, 3) : 0;
    for (size_t k = 0; k < edges.size() && loops > 0; ++k) {
      if (used[k] || rank(edges[k]) == 2) continue;
      addDoor(edges[k].a, edges[k].b, edges[k].wall_x, edges[k].line, edges[k].lo, edges[k].hi, true);
      --loops;
    }
  }

  void addDoor(int a, int b, bool wall_x, float line, float lo, float hi, bool loop) {
    Door d;
    d.room_a = a;
    d.room_b = b;
    d.loop_edge = loop;
    d.width = std::round(std::min(rng_.uniform(0.8f, 1.2f), hi - lo - 2 * kDoorMargin) * 100.0f) / 100.0f;
    d.height = 2.05f;
    const float c = snap(rng_.uniform(lo + kDoorMargin + d.width / 2, hi - kDoorMargin - d.width / 2));
    const float c0 = c - d.width / 2, c1 = c + d.width / 2;
    d.opening = wall_x ? FloorRect{line - kHalfWall, c0, line + kHalfWall, c1} : FloorRect{c0, line - kHalfWall, c1, line + kHalfWall};
    layout_.doors.push_back(d);
  }

  // ----------------------------------------------------------- materials
  int addTexture(TextureKind kind, int size, const std::string& name) {
    scene_.textures.push_back({name, makeTexture(kind, rng_.fork(), size)});
    return static_cast<int>(scene_.textures.size()) - 1;
  }
  int addMaterial(const std::string& name, int texture, V3 tint, float meters_per_repeat) {
    scene_.materials.push_back({name, tint, texture});
    uv_scale_.push_back(1.0f / meters_per_repeat);
    return static_cast<int>(scene_.materials.size()) - 1;
  }
  V3 tint(float sat) {
    // A pale random hue so rooms sharing a texture still look different.
    const float h = rng_.uniform(0, 6.2832f);
    const V3 c(1.0f + sat * std::cos(h), 1.0f + sat * std::cos(h + 2.094f), 1.0f + sat * std::cos(h + 4.189f));
    return c / c.maxCoeff();
  }

  void makeMaterials() {
    const int wood_floor = addTexture(TextureKind::Wood, 256, "wood_floor");
    const int wood_furn = addTexture(TextureKind::Wood, 256, "wood_furniture");
    const int tiles_floor = addTexture(TextureKind::Tiles, 256, "tiles_floor");
    const int tiles_wall = addTexture(TextureKind::Tiles, 256, "tiles_wall");
    const int carpet = addTexture(TextureKind::Carpet, 256, "carpet");
    const int plaster = addTexture(TextureKind::Plaster, 256, "plaster");
    const int paper_a = addTexture(TextureKind::Wallpaper, 256, "wallpaper_a");
    const int paper_b = addTexture(TextureKind::Wallpaper, 256, "wallpaper_b");
    const int fabric_a = addTexture(TextureKind::Fabric, 128, "fabric_a");
    const int fabric_b = addTexture(TextureKind::Fabric, 128, "fabric_b");
    const int leaves = addTexture(TextureKind::Foliage, 128, "foliage");
    std::vector<int> paintings, posters;
    for (int i = 0; i < 3; ++i) paintings.push_back(addTexture(TextureKind::Painting, 128, fmt::format("painting_{}", i)));
    for (int i = 0; i < 2; ++i) posters.push_back(addTexture(TextureKind::Poster, 128, fmt::format("poster_{}", i)));
    const int window_tex = addTexture(TextureKind::Window, 128, "window");

    mat_.wood = addMaterial("wood", wood_furn, tint(0.15f), 1.0f);
    mat_.dark_wood = addMaterial("dark_wood", wood_furn, V3(0.45f, 0.4f, 0.38f), 1.0f);
    mat_.fabric_a = addMaterial("fabric_a", fabric_a, V3::Ones(), 0.8f);
    mat_.fabric_b = addMaterial("fabric_b", fabric_b, V3::Ones(), 0.8f);
    mat_.counter_top = addMaterial("counter_top", tiles_wall, tint(0.1f), 0.8f);
    mat_.foliage = addMaterial("foliage", leaves, V3::Ones(), 0.5f);
    mat_.pot = addMaterial("pot", plaster, V3(0.85f, 0.5f, 0.35f), 0.6f);
    mat_.column = addMaterial("column", plaster, tint(0.1f), 1.0f);
    mat_.white = addMaterial("white", plaster, V3(0.95f, 0.95f, 0.93f), 1.5f);
    mat_.screen = addMaterial("screen", fabric_b, V3(0.15f, 0.15f, 0.17f), 0.5f);
    for (size_t i = 0; i < paintings.size(); ++i) mat_.paintings.push_back(addMaterial(fmt::format("painting_{}", i), paintings[i], V3::Ones(), 1.0f));
    for (size_t i = 0; i < posters.size(); ++i) mat_.posters.push_back(addMaterial(fmt::format("poster_{}", i), posters[i], V3::Ones(), 1.0f));
    mat_.window = addMaterial("window", window_tex, V3::Ones(), 1.0f);

    for (const Room& room : layout_.rooms) {
      Look look;
      int floor_tex = wood_floor, wall_tex = plaster;
      float floor_rep = 1.2f, wall_rep = 1.0f;
      switch (room.kind) {
        case RoomKind::LivingRoom: floor_tex = rng_.chance(0.6) ? wood_floor : carpet; wall_tex = rng_.chance(0.5) ? paper_a : plaster; break;
        case RoomKind::Kitchen: floor_tex = tiles_floor; wall_tex = rng_.chance(0.5) ? tiles_wall : plaster; break;
        case RoomKind::Bedroom: floor_tex = rng_.chance(0.6) ? carpet : wood_floor; wall_tex = rng_.chance(0.5) ? paper_a : paper_b; break;
        case RoomKind::Bath: floor_tex = tiles_floor; wall_tex = tiles_wall; break;
        case RoomKind::Hall: floor_tex = wood_floor; wall_tex = rng_.chance(0.5) ? plaster : paper_b; break;
      }
      if (floor_tex == carpet) floor_rep = 1.0f;
      if (floor_tex == tiles_floor) floor_rep = 1.2f;
      if (wall_tex == plaster) wall_rep = 2.0f;
      if (wall_tex == tiles_wall) wall_rep = 0.9f;
      look.floor = addMaterial(room.name + "/floor", floor_tex, tint(0.12f), floor_rep);
      look.wall = addMaterial(room.name + "/wall", wall_tex, tint(0.2f), wall_rep);
      look.ceiling = addMaterial(room.name + "/ceiling", plaster, tint(0.06f) * 0.97f, 2.0f);
      const bool warm = rng_.chance(0.6);
      look.light_color = warm ? V3(1.0f, rng_.uniform(0.85f, 0.97f), rng_.uniform(0.7f, 0.9f))
                              : V3(rng_.uniform(0.8f, 0.92f), rng_.uniform(0.9f, 1.0f), 1.0f);
      look.intensity = rng_.uniform(0.85f, 1.15f);
      looks_.push_back(look);
    }
  }

  // ------------------------------------------------------------ geometry
  /// Appends quad a, b, c, d (a loop) facing `n`, with world-planar UVs
  /// (meters * scale) chosen by the dominant normal axis so textures line up
  /// across neighbouring quads and are never mirrored.
  void quad(int room, int material, V3 a, V3 b, V3 c, V3 d, const V3& n) {
    const float s = uv_scale_[static_cast<size_t>(material)];
    auto uv = [&](const V3& p) -> V2 {
      if (std::fabs(n.y()) > 0.5f) return V2(p.x(), -p.z()) * s;
      if (std::fabs(n.z()) > 0.5f) return V2(n.z() > 0 ? p.x() : -p.x(), p.y()) * s;
      return V2(n.x() > 0 ? -p.z() : p.z(), p.y()) * s;
    };
    quadUv(room, material, {a, b, c, d}, {uv(a), uv(b), uv(c), uv(d)}, n);
  }

  void quadUv(int room, int material, const std::array<V3, 4>& p, const std::array<V2, 4>& t, const V3& n) {
    sim::Mesh& m = room_meshes_[static_cast<size_t>(room)][material];
    const auto base = static_cast<uint32_t>(m.positions.size());
    for (int i = 0; i < 4; ++i) {
      m.positions.push_back(p[static_cast<size_t>(i)]);
      m.normals.push_back(n);
      m.uvs.push_back(t[static_cast<size_t>(i)]);
      m.colors.push_back(V3::Ones());
    }
    // Wind the two triangles so they face `n` (front faces are counter-clockwise).
    if ((p[1] - p[0]).cross(p[3] - p[0]).dot(n) >= 0) {
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    } else {
      m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  }

  /// Horizontal rectangle at height y facing up (+1) or down (-1), split
  /// into cells of at most `cell` meters so baked light varies across it.
  void horizontal(int room, int material, const FloorRect& r, float y, float up, float cell) {
    const int nx = std::max(1, static_cast<int>(std::ceil(r.width() / cell)));
    const int nz = std::max(1, static_cast<int>(std::ceil(r.depth() / cell)));
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nz; ++j) {
        const float x0 = r.x0 + r.width() * i / nx, x1 = r.x0 + r.width() * (i + 1) / nx;
        const float z0 = r.z0 + r.depth() * j / nz, z1 = r.z0 + r.depth() * (j + 1) / nz;
        quad(room, material, V3(x0, y, z0), V3(x1, y, z0), V3(x1, y, z1), V3(x0, y, z1), V3(0, up, 0));
      }
    }
  }

  /// Vertical wall piece from floor point p0 to p1 (x, z), heights y0..y1,
  /// facing `n`; split every <= 2 m for the light bake.
  void wall(int room, int material, V2 p0, V2 p1, float y0, float y1, const V3& n) {
    const float len = (p1 - p0).norm();
    if (len < 1e-3f || y1 - y0 < 1e-3f) return;
    const int k = std::max(1, static_cast<int>(std::ceil(len / 2.0f)));
    for (int i = 0; i < k; ++i) {
      const V2 a = p0 + (p1 - p0) * (static_cast<float>(i) / k), b = p0 + (p1 - p0) * (static_cast<float>(i + 1) / k);
      quad(room, material, V3(a.x(), y0, a.y()), V3(b.x(), y0, b.y()), V3(b.x(), y1, b.y()), V3(a.x(), y1, a.y()), n);
    }
  }

  std::array<Side, 4> sides(int room) const {
    const FloorRect& f = layout_.rooms[static_cast<size_t>(room)].footprint;
    const FloorRect& B = layout_.bounds;
    const float e = kHalfWall + 1e-3f;
    return {{{V2(f.x0, f.z0), V2(1, 0), V2(0, 1), f.width(), f.z0 - B.z0 < e},
             {V2(f.x0, f.z1), V2(1, 0), V2(0, -1), f.width(), B.z1 - f.z1 < e},
             {V2(f.x0, f.z0), V2(0, 1), V2(1, 0), f.depth(), f.x0 - B.x0 < e},
             {V2(f.x1, f.z0), V2(0, 1), V2(-1, 0), f.depth(), B.x1 - f.x1 < e}}};
  }

  /// Doors cut into side `s` of `room`, as [t0, t1] along the side.
  std::vector<std::pair<float, float>> doorSpans(int room, const Side& s) const {
    std::vector<std::pair<float, float>> spans;
    for (const Door& d : layout_.doors) {
      if (d.room_a != room && d.room_b != room) continue;
      const FloorRect& o = d.opening;
      // The opening's face on this room's side coincides with the side line.
      const bool on_line = s.along.x() > 0.5f
                               ? (o.width() > o.depth() && (std::fabs(o.z0 - s.origin.y()) < 1e-3f || std::fabs(o.z1 - s.origin.y()) < 1e-3f))
                               : (o.depth() > o.width() && (std::fabs(o.x0 - s.origin.x()) < 1e-3f || std::fabs(o.x1 - s.origin.x()) < 1e-3f));
      if (!on_line) continue;
      const float t0 = s.along.x() > 0.5f ? o.x0 - s.origin.x() : o.z0 - s.origin.y();
      const float t1 = s.along.x() > 0.5f ? o.x1 - s.origin.x() : o.z1 - s.origin.y();
      if (t0 >= -1e-3f && t1 <= s.length + 1e-3f) spans.emplace_back(t0, t1);
    }
    std::sort(spans.begin(), spans.end());
    return spans;
  }

  void buildShell(int r) {
    const Room& room = layout_.rooms[static_cast<size_t>(r)];
    const Look& look = looks_[static_cast<size_t>(r)];
    const float H = layout_.wall_height;
    horizontal(r, look.floor, room.footprint, 0.0f, 1.0f, 2.0f);
    horizontal(r, look.ceiling, room.footprint, H, -1.0f, 2.5f);
    for (const Side& s : sides(r)) {
      const V3 n(s.inward.x(), 0, s.inward.y());
      float t = 0;
      for (const auto& [t0, t1] : doorSpans(r, s)) {
        wall(r, look.wall, s.origin + t * s.along, s.origin + t0 * s.along, 0, H, n);
        wall(r, look.wall, s.origin + t0 * s.along, s.origin + t1 * s.along, 2.05f, H, n);  // lintel
        t = t1;
      }
      wall(r, look.wall, s.origin + t * s.along, s.origin + s.length * s.along, 0, H, n);
    }
    // Each door's reveal (jambs, lintel underside, threshold) belongs to room_a.
    for (const Door& d : layout_.doors) {
      if (d.room_a != r) continue;
      const FloorRect& o = d.opening;
      const float h = d.height;
      horizontal(r, look.floor, o, 0.0f, 1.0f, 10.0f);
      horizontal(r, look.wall, o, h, -1.0f, 10.0f);
      if (o.width() > o.depth()) {  // wall along x, opening spans x
        wall(r, look.wall, V2(o.x0, o.z0), V2(o.x0, o.z1), 0, h, V3(1, 0, 0));
        wall(r, look.wall, V2(o.x1, o.z0), V2(o.x1, o.z1), 0, h, V3(-1, 0, 0));
      } else {
        wall(r, look.wall, V2(o.x0, o.z0), V2(o.x1, o.z0), 0, h, V3(0, 0, 1));
        wall(r, look.wall, V2(o.x0, o.z1), V2(o.x1, o.z1), 0, h, V3(0, 0, -1));
      }
    }
  }

  /// Emits a box [lo, hi] with outward faces, except the bottom (never seen
  /// from a camera above the floor), a hidden top, and faces flush with a
  /// wall of the room.
  void box(int r, int material, const V3& lo, const V3& hi, bool skip_top) {
    const FloorRect& f = layout_.rooms[static_cast<size_t>(r)].footprint;
    const float e = 0.005f;
    if (!skip_top && hi.y() < layout_.wall_height - e)
      quad(r, material, V3(lo.x(), hi.y(), lo.z()), V3(hi.x(), hi.y(), lo.z()), V3(hi.x(), hi.y(), hi.z()), V3(lo.x(), hi.y(), hi.z()), V3(0, 1, 0));
    if (lo.z() > f.z0 + e) wall(r, material, V2(lo.x(), lo.z()), V2(hi.x(), lo.z()), lo.y(), hi.y(), V3(0, 0, -1));
    if (hi.z() < f.z1 - e) wall(r, material, V2(lo.x(), hi.z()), V2(hi.x(), hi.z()), lo.y(), hi.y(), V3(0, 0, 1));
    if (lo.x() > f.x0 + e) wall(r, material, V2(lo.x(), lo.z()), V2(lo.x(), hi.z()), lo.y(), hi.y(), V3(-1, 0, 0));
    if (hi.x() < f.x1 - e) wall(r, material, V2(hi.x(), lo.z()), V2(hi.x(), hi.z()), lo.y(), hi.y(), V3(1, 0, 0));
  }

  // ----------------------------------------------------------- furniture
  /// Clearance grid of one room: free cells, walls as the border except at
  /// doorways. Answers "does a 0.5 m corridor still join every doorway?".
  class RoomGrid {
   public:
    RoomGrid(const FloorRect& f, const std::vector<FloorRect>& door_gaps) : f_(f) {
      nx_ = static_cast<int>(std::round(f.width() / kGrid));
      nz_ = static_cast<int>(std::round(f.depth() / kGrid));
      base_ = cv::Mat(nz_ + 2, nx_ + 2, CV_8UC1, cv::Scalar(0));
      base_(cv::Rect(1, 1, nx_, nz_)).setTo(255);
      // Doorway gaps in the border: 0.4 m deep slots beyond the wall.
      for (const FloorRect& g : door_gaps) mark(base_, g, 255, true);
    }
    /// Marks `r` (meters) as blocked (0) or free (255) in `img`.
    void mark(cv::Mat& img, const FloorRect& r, uint8_t value, bool allow_border = false) const {
      const int i0 = std::max(allow_border ? 0 : 1, static_cast<int>(std::floor((r.x0 - f_.x0) / kGrid)) + 1);
      const int i1 = std::min(allow_border ? nx_ + 1 : nx_, static_cast<int>(std::ceil((r.x1 - f_.x0) / kGrid)));
      const int j0 = std::max(allow_border ? 0 : 1, static_cast<int>(std::floor((r.z0 - f_.z0) / kGrid)) + 1);
      const int j1 = std::min(allow_border ? nz_ + 1 : nz_, static_cast<int>(std::ceil((r.z1 - f_.z0) / kGrid)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) img.at<uint8_t>(j, i) = value;
    }
    void block(const FloorRect& r) { mark(base_, r, 0); }
    /// Clearance (m) of each cell to the nearest blocked cell.
    cv::Mat clearance(const cv::Mat& occ) const {
      cv::Mat dist;
      cv::distanceTransform(occ, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      dist = dist * kGrid - 0.5f * kGrid;
      return dist;
    }
    cv::Point cell(const V2& p) const {
      return {std::clamp(static_cast<int>((p.x() - f_.x0) / kGrid) + 1, 1, nx_), std::clamp(static_cast<int>((p.y() - f_.z0) / kGrid) + 1, 1, nz_)};
    }
    V2 center(const cv::Point& c) const { return V2(f_.x0 + (c.x - 0.5f) * kGrid, f_.z0 + (c.y - 0.5f) * kGrid); }

    /// With `extra` blocked too: the cells reachable at >= kCorridor
    /// clearance from the first anchor, or empty when some anchor is cut off.
    std::vector<cv::Point> reachable(const FloorRect* extra, const std::vector<V2>& anchors, cv::Mat* clear_out = nullptr) const {
      cv::Mat occ = base_.clone();
      if (extra) mark(occ, *extra, 0);
      const cv::Mat clear = clearance(occ);
      if (clear_out) *clear_out = clear;
      cv::Mat seen(occ.size(), CV_8UC1, cv::Scalar(0));
      std::vector<cv::Point> out;
      std::deque<cv::Point> queue;
      const cv::Point start = cell(anchors.front());
      if (clear.at<float>(start) < kCorridor) return {};
      queue.push_back(start);
      seen.at<uint8_t>(start) = 1;
      while (!queue.empty()) {
        const cv::Point p = queue.front();
        queue.pop_front();
        out.push_back(p);
        for (const cv::Point d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
          const cv::Point q = p + d;
          if (q.x < 1 || q.y < 1 || q.x > nx_ || q.y > nz_ || seen.at<uint8_t>(q) || clear.at<float>(q) < kCorridor) continue;
          seen.at<uint8_t>(q) = 1;
          queue.push_back(q);
        }
      }
      for (const V2& a : anchors) {
        if (!seen.at<uint8_t>(cell(a))) return {};
      }
      return out;
    }
    int cells() const { return nx_ * nz_; }

   private:
    FloorRect f_;
    int nx_ = 0, nz_ = 0;
    cv::Mat base_;
  };

  struct Piece {
    std::string kind;
    float w, d;  // along the wall, away from it
    std::vector<Part> parts;
  };

  Piece sofa() {
    const float w = snap(rng_.uniform(1.6f, 2.2f)), d = 0.85f;
    const int m = rng_.chance(0.5) ? mat_.fabric_a : mat_.fabric_b;
    return {"sofa", w, d, {{0.2f, w - 0.2f, 0.2f, d, 0, 0.42f, m}, {0, w, 0, 0.2f, 0, 0.85f, m},
                           {0, 0.2f, 0.2f, d, 0, 0.62f, m}, {w - 0.2f, w, 0.2f, d, 0, 0.62f, m}}};
  }
  Piece table(const std::string& kind, float w, float d, float h) {
    Piece p{kind, w, d, {{0, w, 0, d, h - 0.04f, h, mat_.wood}}};
    const float l = 0.05f, in = 0.04f;
    for (float a : {in, w - in - l})
      for (float b : {in, d - in - l}) p.parts.push_back({a, a + l, b, b + l, 0, h - 0.04f, mat_.dark_wood, true});
    return p;
  }
  Piece shelf() {
    const float w = snap(rng_.uniform(0.8f, 1.6f)), d = 0.35f, h = snap(rng_.uniform(1.6f, 2.0f));
    const float s = 0.03f;
    Piece p{"shelf", w, d, {{0, s, 0, d, 0, h, mat_.wood}, {w - s, w, 0, d, 0, h, mat_.wood}, {s, w - s, 0, 0.02f, 0, h, mat_.dark_wood}}};
    const int boards = 4;
    for (int k = 0; k < boards; ++k) {
      const float y = 0.05f + (h - 0.08f) * k / (boards - 1);
      p.parts.push_back({s, w - s, 0.02f, d, y, y + 0.025f, mat_.wood});
      if (k + 1 < boards && rng_.chance(0.7)) {
        // A row of "books" on the board: colourful blocks with edges.
        const float a0 = s + rng_.uniform(0.0f, 0.2f), a1 = w - s - rng_.uniform(0.0f, 0.3f);
        if (a1 - a0 > 0.15f) p.parts.push_back({a0, a1, 0.05f, d - 0.04f, y + 0.025f, y + 0.025f + rng_.uniform(0.18f, 0.3f), rng_.chance(0.5) ? mat_.posters[0] : mat_.paintings[0]});
      }
    }
    return p;
  }
  Piece counter(float w, float d, float h) {
    return {"counter", w, d, {{0, w, 0, d - 0.03f, 0, h - 0.04f, rng_.chance(0.5) ? mat_.wood : mat_.white, true}, {0, w, 0, d, h - 0.04f, h, mat_.counter_top}}};
  }
  Piece bed() {
    const float w = snap(rng_.uniform(1.2f, 1.8f)), L = 2.0f;
    return {"bed", w, L, {{0, w, 0, 0.06f, 0, 1.0f, mat_.dark_wood}, {0, w, 0.06f, L, 0, 0.35f, mat_.wood, true},
                          {0.02f, w - 0.02f, 0.08f, L, 0.35f, 0.55f, mat_.fabric_b},
                          {0.12f, w / 2 - 0.05f, 0.12f, 0.45f, 0.55f, 0.68f, mat_.fabric_a},
                          {w / 2 + 0.05f, w - 0.12f, 0.12f, 0.45f, 0.55f, 0.68f, mat_.fabric_a}}};
  }
  Piece cabinet(const std::string& kind, float w, float d, float h, int m) { return {kind, w, d, {{0, w, 0, d, 0, h, m}}}; }
  Piece tvStand() {
    const float w = snap(rng_.uniform(1.0f, 1.6f));
    return {"tv_stand", w, 0.4f, {{0, w, 0, 0.4f, 0, 0.5f, mat_.dark_wood}, {0.1f, w - 0.1f, 0.08f, 0.13f, 0.5f, 0.5f + (w - 0.2f) * 0.56f, mat_.screen}}};
  }
  Piece plant() {
    const float s = snap(rng_.uniform(0.45f, 0.7f)), top = rng_.uniform(0.9f, 1.6f);
    const float pot = s * 0.6f, o = (s - pot) / 2;
    return {"plant", s, s, {{o, o + pot, o, o + pot, 0, 0.35f, mat_.pot, true}, {0, s, 0, s, 0.35f, top, mat_.foliage}}};
  }
  Piece column() {
    const float s = snap(rng_.uniform(0.25f, 0.4f));
    return {"column", s, s, {{0, s, 0, s, 0, layout_.wall_height, mat_.column, true}}};
  }

  /// Tries to place `p` against a random wall (or free-standing) in room r.
  bool place(int r, Piece p, bool against_wall, RoomGrid& grid, const std::vector<FloorRect>& keepout, const std::vector<V2>& anchors) {
    const Room& room = layout_.rooms[static_cast<size_t>(r)];
    const auto ss = sides(r);
    for (int attempt = 0; attempt < 14; ++attempt) {
      Frame fr;
      if (against_wall) {
        const Side& s = ss[static_cast<size_t>(rng_.range(0, 3))];
        if (p.w > s.length - 0.1f) continue;
        const float t = snap(rng_.uniform(0.0f, s.length - p.w));
        fr = {s.origin + t * s.along, s.along, s.inward};
      } else {
        const bool turn = rng_.chance(0.5);
        const float w = turn ? p.d : p.w, d = turn ? p.w : p.d;
        const float m = 0.55f;  // free-standing pieces keep a corridor to the walls
        if (room.footprint.width() < w + 2 * m || room.footprint.depth() < d + 2 * m) continue;
        const float x = snap(rng_.uniform(room.footprint.x0 + m, room.footprint.x1 - m - w));
        const float z = snap(rng_.uniform(room.footprint.z0 + m, room.footprint.z1 - m - d));
        fr = turn ? Frame{V2(x, z), V2(0, 1), V2(1, 0)} : Frame{V2(x, z), V2(1, 0), V2(0, 1)};
      }
      const V2 c0 = fr.map(0, 0), c1 = fr.map(p.w, p.d);
      const FloorRect foot{std::min(c0.x(), c1.x()), std::min(c0.y(), c1.y()), std::max(c0.x(), c1.x()), std::max(c0.y(), c1.y())};
      if (foot.x0 < room.footprint.x0 - 1e-3f || foot.z0 < room.footprint.z0 - 1e-3f || foot.x1 > room.footprint.x1 + 1e-3f ||
          foot.z1 > room.footprint.z1 + 1e-3f)
        continue;
      bool clash = false;
      for (const FloorRect& k : keepout) clash |= foot.overlaps(k);
      for (const Obstacle& o : layout_.obstacles) {
        if (o.room != r) continue;
        const FloorRect g{o.footprint.x0 - 0.1f, o.footprint.z0 - 0.1f, o.footprint.x1 + 0.1f, o.footprint.z1 + 0.1f};
        clash |= foot.overlaps(g);
      }
      if (clash) continue;
      const std::vector<cv::Point> reach = grid.reachable(&foot, anchors);
      if (reach.empty() || reach.size() < 0.35 * grid.cells()) continue;
      grid.block(foot);
      float top = 0;
      for (const Part& part : p.parts) {
        const V2 a = fr.map(part.a0, part.b0), b = fr.map(part.a1, part.b1);
        box(r, part.material, V3(std::min(a.x(), b.x()), part.y0, std::min(a.y(), b.y())),
            V3(std::max(a.x(), b.x()), part.y1, std::max(a.y(), b.y())), part.skip_top);
        top = std::max(top, part.y1);
      }
      layout_.obstacles.push_back({r, p.kind, foot, top});
      return true;
    }
    return false;
  }

  void furnish(int r) {
    Room& room = layout_.rooms[static_cast<size_t>(r)];
    // Doorways: keep a 0.9 m deep apron free in front of each; anchors are
    // points just inside each door that corridors must keep joined.
    std::vector<FloorRect> keepout, gaps;
    std::vector<V2> anchors;
    for (const Side& s : sides(r)) {
      for (const auto& [t0, t1] : doorSpans(r, s)) {
        const V2 a = s.origin + (t0 - 0.2f) * s.along, b = s.origin + (t1 + 0.2f) * s.along + 0.9f * s.inward;
        keepout.push_back({std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()), std::max(a.y(), b.y())});
        const V2 g0 = s.origin + t0 * s.along - 0.2f * s.inward, g1 = s.origin + t1 * s.along;
        gaps.push_back({std::min(g0.x(), g1.x()), std::min(g0.y(), g1.y()), std::max(g0.x(), g1.x()), std::max(g0.y(), g1.y())});
        anchors.push_back(s.origin + 0.5f * (t0 + t1) * s.along + 0.3f * s.inward);
      }
    }
    RoomGrid grid(room.footprint, gaps);
    const float area = room.footprint.area();
    switch (room.kind) {
      case RoomKind::LivingRoom:
        place(r, sofa(), true, grid, keepout, anchors);
        place(r, table("coffee_table", snap(rng_.uniform(0.9f, 1.2f)), 0.55f, 0.45f), false, grid, keepout, anchors);
        place(r, shelf(), true, grid, keepout, anchors);
        place(r, tvStand(), true, grid, keepout, anchors);
        place(r, plant(), true, grid, keepout, anchors);
        if (area > 16 && rng_.chance(0.6)) place(r, column(), false, grid, keepout, anchors);
        if (area > 22) place(r, table("dining_table", snap(rng_.uniform(1.2f, 1.6f)), 0.85f, 0.75f), false, grid, keepout, anchors);
        break;
      case RoomKind::Kitchen:
        place(r, counter(std::min(snap(rng_.uniform(1.8f, 3.0f)), std::max(room.footprint.width(), room.footprint.depth()) - 0.4f), 0.6f, 0.9f), true,
              grid, keepout, anchors);
        if (rng_.chance(0.6)) place(r, counter(snap(rng_.uniform(1.0f, 1.8f)), 0.6f, 0.9f), true, grid, keepout, anchors);
        place(r, table("dining_table", snap(rng_.uniform(1.0f, 1.5f)), 0.8f, 0.75f), false, grid, keepout, anchors);
        place(r, cabinet("fridge", 0.7f, 0.65f, 1.85f, mat_.white), true, grid, keepout, anchors);
        if (rng_.chance(0.5)) place(r, plant(), true, grid, keepout, anchors);
        break;
      case RoomKind::Bedroom:
        place(r, bed(), true, grid, keepout, anchors);
        if (rng_.chance(0.7)) place(r, cabinet("nightstand", 0.45f, 0.4f, 0.55f, mat_.wood), true, grid, keepout, anchors);
        place(r, cabinet("wardrobe", snap(rng_.uniform(1.0f, 1.6f)), 0.6f, 2.0f, mat_.wood), true, grid, keepout, anchors);
        if (rng_.chance(0.5)) place(r, shelf(), true, grid, keepout, anchors);
        if (rng_.chance(0.5)) place(r, table("desk", snap(rng_.uniform(1.0f, 1.3f)), 0.6f, 0.75f), true, grid, keepout, anchors);
        if (rng_.chance(0.5)) place(r, plant(), true, grid, keepout, anchors);
        break;
      case RoomKind::Bath:
        place(r, cabinet("bathtub", 1.6f, 0.75f, 0.55f, mat_.white), true, grid, keepout, anchors);
        place(r, counter(snap(rng_.uniform(0.8f, 1.2f)), 0.5f, 0.85f), true, grid, keepout, anchors);
        if (rng_.chance(0.4)) place(r, plant(), true, grid, keepout, anchors);
        break;
      case RoomKind::Hall:
        if (rng_.chance(0.7)) place(r, shelf(), true, grid, keepout, anchors);
        if (rng_.chance(0.6)) place(r, plant(), true, grid, keepout, anchors);
        if (rng_.chance(0.4)) place(r, cabinet("bench", snap(rng_.uniform(0.8f, 1.2f)), 0.4f, 0.45f, mat_.wood), true, grid, keepout, anchors);
        if (area > 12 && rng_.chance(0.4)) place(r, column(), false, grid, keepout, anchors);
        break;
    }
    // The free standing position: the reachable cell farthest from anything.
    cv::Mat clear;
    const std::vector<cv::Point> reach = grid.reachable(nullptr, anchors, &clear);
    NAVBENCH_ASSERT(!reach.empty());
    cv::Point best = reach.front();
    for (const cv::Point& p : reach) {
      if (clear.at<float>(p) > clear.at<float>(best) + 1e-6f) best = p;
    }
    const V2 c = grid.center(best);
    room.free_position = V3(c.x(), 0.0f, c.y());
  }

  // --------------------------------------------------------- decorations
  void decorate(int r) {
    const auto ss = sides(r);
    std::array<std::vector<std::pair<float, float>>, 4> taken;
    for (size_t i = 0; i < 4; ++i) {
      for (const auto& [t0, t1] : doorSpans(r, ss[i])) taken[i].emplace_back(t0 - 0.15f, t1 + 0.15f);
    }
    auto blocked = [&](size_t side, float t0, float t1, float y_bottom) {
      for (const auto& [a, b] : taken[side]) {
        if (t0 < b && a < t1) return true;
      }
      const Side& s = ss[side];
      for (const Obstacle& o : layout_.obstacles) {
        if (o.room != r || o.height < y_bottom - 0.05f) continue;
        // Obstacle's extent along the side and its distance from the wall.
        const float a0 = s.along.x() > 0.5f ? o.footprint.x0 - s.origin.x() : o.footprint.z0 - s.origin.y();
        const float a1 = s.along.x() > 0.5f ? o.footprint.x1 - s.origin.x() : o.footprint.z1 - s.origin.y();
        const float near = s.inward.x() + s.inward.y() > 0
                               ? (s.along.x() > 0.5f ? o.footprint.z0 - s.origin.y() : o.footprint.x0 - s.origin.x())
                               : (s.along.x() > 0.5f ? s.origin.y() - o.footprint.z1 : s.origin.x() - o.footprint.x1);
        if (near < 0.8f && t0 < a1 + 0.1f && a0 - 0.1f < t1) return true;
      }
      return false;
    };
    auto put = [&](size_t side, const std::string& kind, int material, float w, float h, float yc, bool framed) {
      const Side& s = ss[side];
      for (int attempt = 0; attempt < 10; ++attempt) {
        if (w > s.length - 0.4f) return false;
        const float t0 = snap(rng_.uniform(0.2f, s.length - 0.2f - w)), t1 = t0 + w;
        if (blocked(side, t0, t1, yc - h / 2)) continue;
        const V3 n(s.inward.x(), 0, s.inward.y());
        auto at = [&](float t, float y, float off) {
          const V2 p = s.origin + t * s.along + off * s.inward;
          return V3(p.x(), y, p.y());
        };
        // Texture "right" runs along the wall as a viewer facing it sees it.
        const bool flip = n.cross(V3(s.along.x(), 0, s.along.y())).y() < 0;
        const float l = flip ? t1 : t0, rr = flip ? t0 : t1;
        if (framed) {
          const float f = 0.05f;
          quad(r, kind == "window" ? mat_.white : mat_.dark_wood, at(t0 - f, yc - h / 2 - f, 0.01f), at(t1 + f, yc - h / 2 - f, 0.01f),
               at(t1 + f, yc + h / 2 + f, 0.01f), at(t0 - f, yc + h / 2 + f, 0.01f), n);
        }
        quadUv(r, material, {at(l, yc - h / 2, 0.02f), at(rr, yc - h / 2, 0.02f), at(rr, yc + h / 2, 0.02f), at(l, yc + h / 2, 0.02f)},
               {V2(0, 0), V2(1, 0), V2(1, 1), V2(0, 1)}, n);
        taken[side].emplace_back(t0 - 0.2f, t1 + 0.2f);
        const V2 c = s.origin + 0.5f * (t0 + t1) * s.along + 0.02f * s.inward;
        layout_.decorations.push_back({r, kind, V3(c.x(), yc, c.y()), n, w, h});
        return true;
      }
      return false;
    };
    for (size_t i = 0; i < 4; ++i) {
      if (ss[i].exterior && ss[i].length >= 1.8f && rng_.chance(0.7)) {
        const float h = rng_.uniform(1.0f, 1.3f);
        put(i, "window", mat_.window, snap(rng_.uniform(0.8f, std::min(1.6f, ss[i].length - 0.6f))), h, 0.9f + h / 2, true);
      }
    }
    const int count = rng_.range(1, 3);
    for (int k = 0; k < count; ++k) {
      const size_t side = static_cast<size_t>(rng_.range(0, 3));
      if (rng_.chance(0.65)) {
        const int m = mat_.paintings[static_cast<size_t>(rng_.range(0, static_cast<int>(mat_.paintings.size()) - 1))];
        put(side, "painting", m, snap(rng_.uniform(0.5f, 1.0f)), rng_.uniform(0.4f, 0.8f), rng_.uniform(1.35f, 1.65f), true);
      } else {
        const int m = mat_.posters[static_cast<size_t>(rng_.range(0, static_cast<int>(mat_.posters.size()) - 1))];
        put(side, "poster", m, snap(rng_.uniform(0.5f, 0.7f)), rng_.uniform(0.7f, 1.0f), rng_.uniform(1.3f, 1.6f), false);
      }
    }
  }

  // ------------------------------------------------------------- light
  void bakeLight(int r) {
    const Room& room = layout_.rooms[static_cast<size_t>(r)];
    const Look& look = looks_[static_cast<size_t>(r)];
    const FloorRect& f = room.footprint;
    const float y = layout_.wall_height - 0.3f;
    std::vector<V3> lights;
    if (std::max(f.width(), f.depth()) > 5.0f) {
      const bool along_x = f.width() >= f.depth();
      for (float t : {0.27f, 0.73f})
        lights.push_back(along_x ? V3(f.x0 + t * f.width(), y, 0.5f * (f.z0 + f.z1)) : V3(0.5f * (f.x0 + f.x1), y, f.z0 + t * f.depth()));
    } else {
      lights.push_back(V3(0.5f * (f.x0 + f.x1), y, 0.5f * (f.z0 + f.z1)));
    }
    for (auto& [mat, mesh] : room_meshes_[static_cast<size_t>(r)]) {
      for (size_t i = 0; i < mesh.positions.size(); ++i) {
        float light = 0.42f;
        for (const V3& l : lights) {
          const V3 d = l - mesh.positions[i];
          const float dist = std::max(d.norm(), 1e-3f);
          const float lambert = std::max(0.0f, mesh.normals[i].dot(d / dist));
          light += 0.8f * lambert / (1.0f + (dist / 3.0f) * (dist / 3.0f));
        }
        mesh.colors[i] = (look.light_color * (look.intensity * light)).cwiseMin(1.0f);
      }
    }
  }

  struct Look {
    int floor = -1, wall = -1, ceiling = -1;
    V3 light_color = V3::Ones();
    float intensity = 1.0f;
  };
  struct SharedMaterials {
    int wood = -1, dark_wood = -1, fabric_a = -1, fabric_b = -1, counter_top = -1, foliage = -1, pot = -1, column = -1, white = -1, screen = -1, window = -1;
    std::vector<int> paintings, posters;
  };

  SeededRng rng_;
  std::string name_;
  HomeLayout layout_;
  sim::Scene scene_;
  std::vector<FloorRect> cells_;
  int hall_cell_ = -1;
  std::vector<float> uv_scale_;
  std::vector<Look> looks_;
  SharedMaterials mat_;
  std::vector<std::map<int, sim::Mesh>> room_meshes_;
};

}  // namespace

Home generateHome(uint64_t seed, const std::string& name) { return Generator(seed, name).run(); }

}  // namespace navbench::scenes
