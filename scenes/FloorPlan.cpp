// The floor plan stage of the home generator: room rectangles (a hall spine
// with rooms on both sides, or recursive splits), room kinds by size, and the
// doors between rooms. Kept apart from meshing so the plan can be read and
// changed on its own; all draws come from the one home rng, in plan order.
#include "scenes/FloorPlan.h"

#include "scenes/HomeDimensions.h"
#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <tuple>
#include <vector>

namespace navbench::scenes {
namespace {

constexpr float kMinRoomSide = 2.2f;   // wall centre line to centre line
constexpr float kDoorMargin = 0.25f;   // door edge to the end of the shared wall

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
    cuts.push_back(snapToGrid(at));
  }
  cuts.push_back(end);
  return cuts;
}

/// Plans one home; cells are room rectangles on wall centre lines.
class FloorPlanner {
 public:
  FloorPlanner(SeededRng& rng, HomeLayout& layout) : rng_(rng), layout_(layout) {}

  void run() {
    planRooms();
    assignKinds();
    planDoors();
  }

 private:
  void planRooms() {
    const float area = rng_.uniform(45.0f, 190.0f);
    const float aspect = rng_.uniform(1.25f, 2.6f);
    float W = snapToGrid(std::sqrt(area * aspect));
    float D = snapToGrid(area / W);
    D = std::max(D, 2.0f * kMinRoomSide + 0.3f);
    const int n_target = std::clamp(static_cast<int>(std::lround(area / 17.0f)) + rng_.range(-1, 1), 3, 10);
    layout_.wall_height = snapToGrid(rng_.uniform(2.5f, 3.0f));

    std::vector<FloorRect> cells;
    hall_cell_ = -1;
    const bool spine = D >= 2 * 2.4f + 1.2f && n_target >= 4 && rng_.chance(0.65);
    if (spine) {
      const float hw = snapToGrid(rng_.uniform(1.2f, 1.6f));
      const bool end_room = W >= 9.0f && rng_.chance(0.5);
      const float e = end_room ? snapToGrid(rng_.uniform(2.6f, 4.0f)) : 0.0f;
      const float L = W - e;
      float zc = snapToGrid(rng_.uniform(0.38f, 0.62f) * (D - hw));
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
        float cut = snapToGrid(rng_.uniform(0.36f, 0.64f) * len);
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

  /// A door of random width and position on the shared wall [lo, hi] at `line`.
  void addDoor(int a, int b, bool wall_x, float line, float lo, float hi, bool loop) {
    Door d;
    d.room_a = a;
    d.room_b = b;
    d.loop_edge = loop;
    d.width = std::round(std::min(rng_.uniform(0.8f, 1.2f), hi - lo - 2 * kDoorMargin) * 100.0f) / 100.0f;
    d.height = 2.05f;
    const float c = snapToGrid(rng_.uniform(lo + kDoorMargin + d.width / 2, hi - kDoorMargin - d.width / 2));
    const float c0 = c - d.width / 2, c1 = c + d.width / 2;
    d.opening = wall_x ? FloorRect{line - kHalfWall, c0, line + kHalfWall, c1} : FloorRect{c0, line - kHalfWall, c1, line + kHalfWall};
    layout_.doors.push_back(d);
  }

  SeededRng& rng_;
  HomeLayout& layout_;
  std::vector<FloorRect> cells_;
  int hall_cell_ = -1;
};

}  // namespace

void planFloor(SeededRng& rng, HomeLayout& layout) { FloorPlanner(rng, layout).run(); }

}  // namespace navbench::scenes
