// Baked lighting for generated homes: lights 0.3 m under the ceiling (two
// along a room longer than 5 m), evaluated once per vertex so nothing is lit
// at run time.
#include "scenes/BakedLight.h"

#include <algorithm>
#include <vector>

namespace navbench::scenes {

void bakeRoomLight(const HomeLayout& layout, const RoomLook& look, int r, std::map<int, sim::Mesh>& meshes) {
  using V3 = Eigen::Vector3f;
  const Room& room = layout.rooms[static_cast<size_t>(r)];
  const FloorRect& f = room.footprint;
  const float y = layout.wall_height - 0.3f;
  std::vector<V3> lights;
  if (std::max(f.width(), f.depth()) > 5.0f) {
    const bool along_x = f.width() >= f.depth();
    for (float t : {0.27f, 0.73f})
      lights.push_back(along_x ? V3(f.x0 + t * f.width(), y, 0.5f * (f.z0 + f.z1)) : V3(0.5f * (f.x0 + f.x1), y, f.z0 + t * f.depth()));
  } else {
    lights.push_back(V3(0.5f * (f.x0 + f.x1), y, 0.5f * (f.z0 + f.z1)));
  }
  for (auto& [mat, mesh] : meshes) {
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

}  // namespace navbench::scenes
