#pragma once
// The immutable scene model every part of navbench reads: triangle meshes with
// materials and textures, in Habitat's frame (Y up, meters). A Scene is built
// once (generated or loaded) and then shared read-only by every simulator.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace navbench::sim {

/// Axis-aligned bounding box (meters). Empty when min > max.
struct Aabb {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f max = Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity());

  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Eigen::Vector3f& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    if (!b.empty()) { extend(b.min); extend(b.max); }
  }
  Eigen::Vector3f size() const { return empty() ? Eigen::Vector3f::Zero() : Eigen::Vector3f(max - min); }
  Eigen::Vector3f center() const { return (min + max) * 0.5f; }
};

/// A texture image: CV_8UC3 in RGB order, top row first.
struct Texture {
  std::string name;
  cv::Mat rgb;
};

/// Surface appearance: colour = texture(uv) * base_color * vertex colour.
struct Material {
  std::string name;
  Eigen::Vector3f base_color = Eigen::Vector3f::Ones();  ///< linear multiplier, 0..1
  int texture = -1;                                       ///< index into Scene::textures, -1 = none
};

/// One triangle mesh with a single material. Generated homes keep one mesh per
/// (room, material) so the renderer can cull whole rooms by their bounds.
struct Mesh {
  std::string name;
  int material = -1;                        ///< index into Scene::materials, -1 = white
  std::vector<Eigen::Vector3f> positions;   ///< meters, world frame
  std::vector<Eigen::Vector3f> normals;     ///< unit, may be empty
  std::vector<Eigen::Vector2f> uvs;         ///< texture coords, v = 0 at the bottom row of the image (OpenGL/assimp convention), may be empty
  std::vector<Eigen::Vector3f> colors;      ///< per-vertex tint (baked light), 0..1, may be empty
  std::vector<uint32_t> indices;            ///< three per triangle

  size_t triangleCount() const { return indices.size() / 3; }
  Aabb bounds() const;
};

struct Scene {
  std::string name;     ///< e.g. "test_03" or the file stem
  std::string source;   ///< file it came from, or "generated"
  std::vector<Texture> textures;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;

  size_t triangleCount() const;
  size_t vertexCount() const;
  Aabb bounds() const;

  /// Checks the model is usable: at least one triangle, finite vertices,
  /// indices in range, attribute arrays sized like positions, material and
  /// texture indices valid. Throws navbench::Error naming `source`, the mesh
  /// and the offending value.
  void validate() const;
};

}  // namespace navbench::sim
