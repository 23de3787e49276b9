#include "sim/Scene.h"

#include "core/Error.h"

namespace navbench::sim {

Aabb Mesh::bounds() const {
  Aabb box;
  for (const auto& p : positions) box.extend(p);
  return box;
}

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const auto& m : meshes) n += m.triangleCount();
  return n;
}

size_t Scene::vertexCount() const {
  size_t n = 0;
  for (const auto& m : meshes) n += m.positions.size();
  return n;
}

Aabb Scene::bounds() const {
  Aabb box;
  for (const auto& m : meshes) box.extend(m.bounds());
  return box;
}

void Scene::validate() const {
  const std::string where = source.empty() ? name : source;
  if (triangleCount() == 0) fail("{}: scene has no triangles", where);
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    const Mesh& m = meshes[mi];
    const std::string mesh = m.name.empty() ? fmt::format("#{}", mi) : m.name;
    if (m.indices.size() % 3 != 0) {
      fail("{}: mesh '{}' has {} indices, not a multiple of 3", where, mesh, m.indices.size());
    }
    for (size_t v = 0; v < m.positions.size(); ++v) {
      if (!m.positions[v].allFinite()) {
        fail("{}: mesh '{}' vertex {} is not finite ({}, {}, {})", where, mesh, v, m.positions[v].x(),
             m.positions[v].y(), m.positions[v].z());
      }
    }
    for (uint32_t idx : m.indices) {
      if (idx >= m.positions.size()) {
        fail("{}: mesh '{}' index {} out of range ({} vertices)", where, mesh, idx, m.positions.size());
      }
    }
    auto sized = [&](size_t n, const char* what) {
      if (n != 0 && n != m.positions.size()) {
        fail("{}: mesh '{}' has {} {} for {} vertices", where, mesh, n, what, m.positions.size());
      }
    };
    sized(m.normals.size(), "normals");
    sized(m.uvs.size(), "uvs");
    sized(m.colors.size(), "colors");
    if (m.material < -1 || m.material >= static_cast<int>(materials.size())) {
      fail("{}: mesh '{}' material {} out of range", where, mesh, m.material);
    }
  }
  for (const auto& mat : materials) {
    if (mat.texture < -1 || mat.texture >= static_cast<int>(textures.size())) {
      fail("{}: material '{}' texture {} out of range", where, mat.name, mat.texture);
    }
  }
  for (const auto& tex : textures) {
    if (tex.rgb.empty() || tex.rgb.type() != CV_8UC3) {
      fail("{}: texture '{}' is empty or not 8-bit RGB", where, tex.name);
    }
  }
}

}  // namespace navbench::sim
