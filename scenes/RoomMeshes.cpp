// Mesh primitives for generated homes: planar-UV quads, floor/ceiling grids,
// wall strips and furniture boxes, emitted into per-room, per-material
// meshes. Surfaces are split into cells so the per-vertex light bake varies.
#include "scenes/RoomMeshes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace navbench::scenes {
namespace {
using V3 = Eigen::Vector3f;
using V2 = Eigen::Vector2f;
}  // namespace

RoomMeshes::RoomMeshes(const HomeLayout& layout, const std::vector<float>& uv_scale)
    : layout_(layout), uv_scale_(uv_scale), meshes_(layout.rooms.size()) {}

void RoomMeshes::quad(int room, int material, V3 a, V3 b, V3 c, V3 d, const V3& n) {
  const float s = uv_scale_[static_cast<size_t>(material)];
  auto uv = [&](const V3& p) -> V2 {
    if (std::fabs(n.y()) > 0.5f) return V2(p.x(), -p.z()) * s;
    if (std::fabs(n.z()) > 0.5f) return V2(n.z() > 0 ? p.x() : -p.x(), p.y()) * s;
    return V2(n.x() > 0 ? -p.z() : p.z(), p.y()) * s;
  };
  quadUv(room, material, {a, b, c, d}, {uv(a), uv(b), uv(c), uv(d)}, n);
}

void RoomMeshes::quadUv(int room, int material, const std::array<V3, 4>& p, const std::array<V2, 4>& t, const V3& n) {
  sim::Mesh& m = meshes_[static_cast<size_t>(room)][material];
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

void RoomMeshes::horizontal(int room, int material, const FloorRect& r, float y, float up, float cell) {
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

void RoomMeshes::wall(int room, int material, V2 p0, V2 p1, float y0, float y1, const V3& n) {
  const float len = (p1 - p0).norm();
  if (len < 1e-3f || y1 - y0 < 1e-3f) return;
  const int k = std::max(1, static_cast<int>(std::ceil(len / 2.0f)));
  for (int i = 0; i < k; ++i) {
    const V2 a = p0 + (p1 - p0) * (static_cast<float>(i) / k), b = p0 + (p1 - p0) * (static_cast<float>(i + 1) / k);
    quad(room, material, V3(a.x(), y0, a.y()), V3(b.x(), y0, b.y()), V3(b.x(), y1, b.y()), V3(a.x(), y1, a.y()), n);
  }
}

void RoomMeshes::box(int r, int material, const V3& lo, const V3& hi, bool skip_top) {
  const FloorRect& f = layout_.rooms[static_cast<size_t>(r)].footprint;
  const float e = 0.005f;
  if (!skip_top && hi.y() < layout_.wall_height - e)
    quad(r, material, V3(lo.x(), hi.y(), lo.z()), V3(hi.x(), hi.y(), lo.z()), V3(hi.x(), hi.y(), hi.z()), V3(lo.x(), hi.y(), hi.z()), V3(0, 1, 0));
  if (lo.z() > f.z0 + e) wall(r, material, V2(lo.x(), lo.z()), V2(hi.x(), lo.z()), lo.y(), hi.y(), V3(0, 0, -1));
  if (hi.z() < f.z1 - e) wall(r, material, V2(lo.x(), hi.z()), V2(hi.x(), hi.z()), lo.y(), hi.y(), V3(0, 0, 1));
  if (lo.x() > f.x0 + e) wall(r, material, V2(lo.x(), lo.z()), V2(lo.x(), hi.z()), lo.y(), hi.y(), V3(-1, 0, 0));
  if (hi.x() < f.x1 - e) wall(r, material, V2(hi.x(), lo.z()), V2(hi.x(), hi.z()), lo.y(), hi.y(), V3(1, 0, 0));
}

std::map<int, sim::Mesh>& RoomMeshes::room(int room) { return meshes_[static_cast<size_t>(room)]; }

void RoomMeshes::moveInto(sim::Scene& scene) {
  for (size_t r = 0; r < meshes_.size(); ++r) {
    for (auto& [mat, mesh] : meshes_[r]) {
      if (mesh.indices.empty()) continue;
      mesh.name = layout_.rooms[r].name + "/" + scene.materials[static_cast<size_t>(mat)].name;
      mesh.material = mat;
      scene.meshes.push_back(std::move(mesh));
    }
  }
}

}  // namespace navbench::scenes
