#include "eval/MapOverlay.h"

#include <cmath>
#include <set>

namespace navbench::eval {

int overlayNavigable(scenes::TopDownMap& map, const nav::NavigableSpace& space) {
  const auto& levels = space.levels();
  if (levels.empty()) return 0;
  int level = 0;
  for (int l = 1; l < static_cast<int>(levels.size()); ++l) {
    if (std::abs(levels[l].height - map.floor_y) < std::abs(levels[level].height - map.floor_y)) level = l;
  }
  const int largest = space.largestIsland();
  // Distinct hues for the smaller islands (RGB).
  static const cv::Vec3b kPalette[] = {{230, 120, 40}, {60, 120, 230}, {200, 60, 200},
                                       {230, 200, 40}, {40, 200, 200}, {230, 60, 60}};
  const cv::Vec3b kMain(40, 190, 70);
  std::set<int> drawn;
  const auto& t = map.transform;
  for (int y = 0; y < map.rgb.rows; ++y) {
    auto* row = map.rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < map.rgb.cols; ++x) {
      const Eigen::Vector2f w = t.toWorld({x + 0.5f, y + 0.5f});
      const int island = space.islandAt(level, space.colOf(w.x()), space.rowOf(w.y()));
      if (island < 0) continue;
      drawn.insert(island);
      const cv::Vec3b tint = island == largest ? kMain : kPalette[island % 6];
      for (int c = 0; c < 3; ++c) row[x][c] = static_cast<uint8_t>(0.55f * row[x][c] + 0.45f * tint[c]);
    }
  }
  return static_cast<int>(drawn.size());
}

}  // namespace navbench::eval
