#include "scenes/MeshBuilder.h"

#include <Eigen/Geometry>  // cross()

namespace navbench::scenes {

void addQuad(sim::Mesh& mesh, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
             const Eigen::Vector3f& c, const Eigen::Vector3f& d, const Eigen::Vector3f& color,
             float uv_scale) {
  const Eigen::Vector3f n = (b - a).cross(d - a).normalized();
  // Planar UVs along the quad's own edges, in meters.
  const Eigen::Vector3f u_axis = (b - a).normalized();
  const Eigen::Vector3f v_axis = n.cross(u_axis);
  const auto base = static_cast<uint32_t>(mesh.positions.size());
  for (const Eigen::Vector3f* p : {&a, &b, &c, &d}) {
    const Eigen::Vector3f rel = *p - a;
    mesh.positions.push_back(*p);
    mesh.normals.push_back(n);
    mesh.uvs.emplace_back(rel.dot(u_axis) * uv_scale, rel.dot(v_axis) * uv_scale);
    mesh.colors.push_back(color);
  }
  mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

void addBox(sim::Mesh& mesh, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
            const Eigen::Vector3f& color, float uv_scale) {
  const float x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  using V = Eigen::Vector3f;
  addQuad(mesh, V(x0, y0, z1), V(x1, y0, z1), V(x1, y1, z1), V(x0, y1, z1), color, uv_scale);  // +z
  addQuad(mesh, V(x1, y0, z0), V(x0, y0, z0), V(x0, y1, z0), V(x1, y1, z0), color, uv_scale);  // -z
  addQuad(mesh, V(x1, y0, z1), V(x1, y0, z0), V(x1, y1, z0), V(x1, y1, z1), color, uv_scale);  // +x
  addQuad(mesh, V(x0, y0, z0), V(x0, y0, z1), V(x0, y1, z1), V(x0, y1, z0), color, uv_scale);  // -x
  addQuad(mesh, V(x0, y1, z1), V(x1, y1, z1), V(x1, y1, z0), V(x0, y1, z0), color, uv_scale);  // +y
  addQuad(mesh, V(x0, y0, z0), V(x1, y0, z0), V(x1, y0, z1), V(x0, y0, z1), color, uv_scale);  // -y
}

}  // namespace navbench::scenes
