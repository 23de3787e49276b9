// Wall decorations for generated homes: picks spots along each side that
// miss doors and furniture, and emits the textured quad (with a frame for
// windows and paintings) slightly off the wall so it never z-fights.
#include "scenes/WallDecorations.h"

#include "scenes/HomeDimensions.h"
#include "scenes/RoomSides.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace navbench::scenes {

void decorateRoom(SeededRng& rng, const SharedMaterials& mat, int r, HomeLayout& layout, RoomMeshes& meshes) {
  using V3 = Eigen::Vector3f;
  using V2 = Eigen::Vector2f;
  const auto ss = roomSides(layout, r);
  std::array<std::vector<std::pair<float, float>>, 4> taken;
  for (size_t i = 0; i < 4; ++i) {
    for (const auto& [t0, t1] : doorSpans(layout, r, ss[i])) taken[i].emplace_back(t0 - 0.15f, t1 + 0.15f);
  }
  auto blocked = [&](size_t side, float t0, float t1, float y_bottom) {
    for (const auto& [a, b] : taken[side]) {
      if (t0 < b && a < t1) return true;
    }
    const WallSide& s = ss[side];
    for (const Obstacle& o : layout.obstacles) {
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
    const WallSide& s = ss[side];
    for (int attempt = 0; attempt < 10; ++attempt) {
      if (w > s.length - 0.4f) return false;
      const float t0 = snapToGrid(rng.uniform(0.2f, s.length - 0.2f - w)), t1 = t0 + w;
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
        meshes.quad(r, kind == "window" ? mat.white : mat.dark_wood, at(t0 - f, yc - h / 2 - f, 0.01f), at(t1 + f, yc - h / 2 - f, 0.01f),
                    at(t1 + f, yc + h / 2 + f, 0.01f), at(t0 - f, yc + h / 2 + f, 0.01f), n);
      }
      meshes.quadUv(r, material, {at(l, yc - h / 2, 0.02f), at(rr, yc - h / 2, 0.02f), at(rr, yc + h / 2, 0.02f), at(l, yc + h / 2, 0.02f)},
                    {V2(0, 0), V2(1, 0), V2(1, 1), V2(0, 1)}, n);
      taken[side].emplace_back(t0 - 0.2f, t1 + 0.2f);
      const V2 c = s.origin + 0.5f * (t0 + t1) * s.along + 0.02f * s.inward;
      layout.decorations.push_back({r, kind, V3(c.x(), yc, c.y()), n, w, h});
      return true;
    }
    return false;
  };
  for (size_t i = 0; i < 4; ++i) {
    if (ss[i].exterior && ss[i].length >= 1.8f && rng.chance(0.7)) {
      const float h = rng.uniform(1.0f, 1.3f);
      put(i, "window", mat.window, snapToGrid(rng.uniform(0.8f, std::min(1.6f, ss[i].length - 0.6f))), h, 0.9f + h / 2, true);
    }
  }
  const int count = rng.range(1, 3);
  for (int k = 0; k < count; ++k) {
    const size_t side = static_cast<size_t>(rng.range(0, 3));
    // Centre height, then height, then width: the order GCC gave these draws
    // when they were unsequenced arguments of put() and the homes were recorded.
    if (rng.chance(0.65)) {
      const int m = mat.paintings[static_cast<size_t>(rng.range(0, static_cast<int>(mat.paintings.size()) - 1))];
      const float yc = rng.uniform(1.35f, 1.65f);
      const float h = rng.uniform(0.4f, 0.8f);
      put(side, "painting", m, snapToGrid(rng.uniform(0.5f, 1.0f)), h, yc, true);
    } else {
      const int m = mat.posters[static_cast<size_t>(rng.range(0, static_cast<int>(mat.posters.size()) - 1))];
      const float yc = rng.uniform(1.3f, 1.6f);
      const float h = rng.uniform(0.7f, 1.0f);
      put(side, "poster", m, snapToGrid(rng.uniform(0.5f, 0.7f)), h, yc, false);
    }
  }
}

}  // namespace navbench::scenes
