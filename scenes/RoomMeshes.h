#pragma once
// Internal to scenes/ (the home generator): the geometry being built, one
// sim::Mesh per (room, material), and the primitives every stage emits into
// it. Keeping meshes per room lets the renderer cull a room by its bounds;
// keeping the primitives here gives all surfaces the same UV and winding rules.
#include "scenes/HomeGenerator.h"
#include "sim/Scene.h"

#include <Eigen/Core>

#include <array>
#include <map>
#include <vector>

namespace navbench::scenes {

/// Per-room, per-material meshes of one home under construction.
class RoomMeshes {
 public:
  /// One (empty) mesh map per room of `layout`; `uv_scale` gives each
  /// material's texture repeats per meter. Both must outlive this object.
  RoomMeshes(const HomeLayout& layout, const std::vector<float>& uv_scale);

  /// Appends quad a, b, c, d (a loop) facing `n`, with world-planar UVs
  /// (meters * scale) chosen by the dominant normal axis so textures line up
  /// across neighbouring quads and are never mirrored.
  void quad(int room, int material, Eigen::Vector3f a, Eigen::Vector3f b, Eigen::Vector3f c, Eigen::Vector3f d,
            const Eigen::Vector3f& n);

  /// Appends quad p[0..3] facing `n` with explicit texture coordinates.
  void quadUv(int room, int material, const std::array<Eigen::Vector3f, 4>& p, const std::array<Eigen::Vector2f, 4>& t,
              const Eigen::Vector3f& n);

  /// Horizontal rectangle at height y facing up (+1) or down (-1), split
  /// into cells of at most `cell` meters so baked light varies across it.
  void horizontal(int room, int material, const FloorRect& r, float y, float up, float cell);

  /// Vertical wall piece from floor point p0 to p1 (x, z), heights y0..y1,
  /// facing `n`; split every <= 2 m for the light bake.
  void wall(int room, int material, Eigen::Vector2f p0, Eigen::Vector2f p1, float y0, float y1, const Eigen::Vector3f& n);

  /// Emits a box [lo, hi] with outward faces, except the bottom (never seen
  /// from a camera above the floor), a hidden top, and faces flush with a
  /// wall of the room.
  void box(int room, int material, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, bool skip_top);

  /// The meshes of `room`, by material index.
  std::map<int, sim::Mesh>& room(int room);

  /// Moves every non-empty mesh into `scene.meshes` (rooms in order, then
  /// materials by index), named "<room>/<material>".
  void moveInto(sim::Scene& scene);

 private:
  const HomeLayout& layout_;
  const std::vector<float>& uv_scale_;
  std::vector<std::map<int, sim::Mesh>> meshes_;
};

}  // namespace navbench::scenes
