#pragma once
// Hand-built scenes with known geometry for tests: exact wall distances,
// doorway widths and pillar positions, so assertions can be computed by hand.
#include "scenes/HomeGenerator.h"
#include "scenes/MeshBuilder.h"
#include "sim/CollisionWorld.h"
#include "sim/Scene.h"
#include "sim/Simulator.h"

#include <opencv2/imgproc.hpp>

#include <memory>

namespace navbench::testing {

/// Checkerboard texture (RGB) with `cells` x `cells` squares, for visible detail.
inline sim::Texture checkerTexture(int size = 64, int cells = 8) {
  sim::Texture t;
  t.name = "checker";
  t.rgb = cv::Mat(size, size, CV_8UC3);
  const int cell = size / cells;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const bool dark = ((x / cell) + (y / cell)) % 2 == 0;
      t.rgb.at<cv::Vec3b>(y, x) = dark ? cv::Vec3b(40, 60, 160) : cv::Vec3b(230, 220, 200);
    }
  }
  return t;
}

/// A closed rectangular room: interior floor spans x in [x0, x1], z in [z0, z1]
/// at y = 0, ceiling at `height`; walls are boxes `thickness` thick outside the
/// interior. Mesh 0 is the floor, mesh 1 the walls, mesh 2 the ceiling; mesh 3
/// holds any obstacles added later with addObstacle().
inline sim::Scene boxRoom(float x0, float z0, float x1, float z1, float height = 2.5f,
                          float thickness = 0.2f) {
  using V = Eigen::Vector3f;
  sim::Scene s;
  s.name = "box_room";
  s.source = "generated";
  s.textures.push_back(checkerTexture());
  s.materials.push_back({"floor", V(1, 1, 1), 0});
  s.materials.push_back({"wall", V(0.9f, 0.8f, 0.7f), 0});
  s.materials.push_back({"ceiling", V(0.8f, 0.8f, 0.8f), -1});
  s.materials.push_back({"obstacle", V(0.3f, 0.7f, 0.3f), 0});
  s.meshes.resize(4);
  const char* names[] = {"floor", "walls", "ceiling", "obstacles"};
  for (int i = 0; i < 4; ++i) {
    s.meshes[i].name = names[i];
    s.meshes[i].material = i;
  }
  const float t = thickness;
  scenes::addBox(s.meshes[0], V(x0 - t, -t, z0 - t), V(x1 + t, 0, z1 + t));
  scenes::addBox(s.meshes[1], V(x0 - t, 0, z0 - t), V(x0, height, z1 + t));  // west
  scenes::addBox(s.meshes[1], V(x1, 0, z0 - t), V(x1 + t, height, z1 + t));  // east
  scenes::addBox(s.meshes[1], V(x0, 0, z0 - t), V(x1, height, z0));          // north (-z)
  scenes::addBox(s.meshes[1], V(x0, 0, z1), V(x1, height, z1 + t));          // south (+z)
  scenes::addBox(s.meshes[2], V(x0 - t, height, z0 - t), V(x1 + t, height + t, z1 + t));
  return s;
}

/// Adds an axis-aligned obstacle box (floor to `top`) to mesh 3 of a boxRoom.
inline void addObstacle(sim::Scene& s, float x0, float z0, float x1, float z1, float top = 2.5f) {
  scenes::addBox(s.meshes[3], Eigen::Vector3f(x0, 0, z0), Eigen::Vector3f(x1, top, z1));
}

/// Two rooms side by side along x, split by a wall at x = 0 (thickness 0.2,
/// from x = -0.1 to 0.1) with a doorway `door_width` wide centred on z = 0.
/// Interiors: x in [-4, -0.1] and [0.1, 4], z in [-3, 3].
inline sim::Scene twoRoomsWithDoor(float door_width, float height = 2.5f) {
  sim::Scene s = boxRoom(-4, -3, 4, 3, height);
  const float half = door_width * 0.5f;
  addObstacle(s, -0.1f, -3.0f, 0.1f, -half, height);
  addObstacle(s, -0.1f, half, 0.1f, 3.0f, height);
  return s;
}

/// True when (x, z) lies inside a room of a generated home with `margin` to
/// spare and `margin` away from every obstacle's footprint.
inline bool clearSpot(const scenes::HomeLayout& l, float x, float z, float margin) {
  bool in_room = false;
  for (const auto& r : l.rooms) {
    const auto& f = r.footprint;
    in_room = in_room || (x > f.x0 + margin && x < f.x1 - margin && z > f.z0 + margin && z < f.z1 - margin);
  }
  if (!in_room) return false;
  for (const auto& o : l.obstacles) {
    const auto& f = o.footprint;
    if (x > f.x0 - margin && x < f.x1 + margin && z > f.z0 - margin && z < f.z1 + margin) return false;
  }
  return true;
}

inline std::shared_ptr<const sim::Scene> share(sim::Scene s) {
  return std::make_shared<const sim::Scene>(std::move(s));
}

/// A pose on the floor (y = 0) at (x, z), heading `yaw` radians.
inline sim::Pose floorPose(float x, float z, float yaw = 0.0f) {
  sim::Pose p;
  p.position = Eigen::Vector3f(x, 0, z);
  p.yaw = yaw;
  return p;
}

/// A simulator of `scene` with its own collision world, as `config` says.
inline std::unique_ptr<sim::Simulator> simulatorOf(sim::Scene scene, const sim::SimulatorConfig& config = {}) {
  auto shared = share(std::move(scene));
  auto world = std::make_shared<const sim::CollisionWorld>(*shared);
  return std::make_unique<sim::Simulator>(shared, world, config);
}

/// The same without rendering: motion only.
inline std::unique_ptr<sim::Simulator> motionSimulator(sim::Scene scene, sim::SimulatorConfig config = {}) {
  config.render = false;
  return simulatorOf(std::move(scene), config);
}

}  // namespace navbench::testing
