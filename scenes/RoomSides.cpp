// Room sides and their door spans, derived from the floor plan alone; shared
// by the shell, furniture placement and decorations so all agree on where a
// wall is and where it is open.
#include "scenes/RoomSides.h"

#include "scenes/HomeDimensions.h"

#include <algorithm>
#include <cmath>

namespace navbench::scenes {

std::array<WallSide, 4> roomSides(const HomeLayout& layout, int room) {
  using V2 = Eigen::Vector2f;
  const FloorRect& f = layout.rooms[static_cast<size_t>(room)].footprint;
  const FloorRect& B = layout.bounds;
  const float e = kHalfWall + 1e-3f;
  return {{{V2(f.x0, f.z0), V2(1, 0), V2(0, 1), f.width(), f.z0 - B.z0 < e},
           {V2(f.x0, f.z1), V2(1, 0), V2(0, -1), f.width(), B.z1 - f.z1 < e},
           {V2(f.x0, f.z0), V2(0, 1), V2(1, 0), f.depth(), f.x0 - B.x0 < e},
           {V2(f.x1, f.z0), V2(0, 1), V2(-1, 0), f.depth(), B.x1 - f.x1 < e}}};
}

std::vector<std::pair<float, float>> doorSpans(const HomeLayout& layout, int room, const WallSide& s) {
  std::vector<std::pair<float, float>> spans;
  for (const Door& d : layout.doors) {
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

}  // namespace navbench::scenes
