#pragma once
// An independent reference for geodesic distances (tests and `navbench bench
// geodesic`), sharing nothing with the exact free space or the geodesic but
// the definition of what the body touches (sliceTriangle):
//  - the mesh slice is rasterized at a fine resolution (1 cm by default) with
//    OpenCV: obstacle pixels are those the body band's triangles cover, floor
//    pixels those the walkable triangles at the floor height cover;
//  - a pixel is free when it is floor and the exact Euclidean distance
//    transform to the nearest obstacle pixel is at least the agent radius;
//  - a path is the 8-connected A* over free pixels pulled taut against the
//    pixels' corners (the any-angle shortest path of its homotopy class).
// Slow (about a second per query on a home): meant for dozens of queries.
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "sim/CollisionWorld.h"
#include "sim/Scene.h"

#include <map>
#include <memory>
#include <mutex>

namespace navbench::nav {

class RasterReference {
 public:
  /// Rasterizes `scene` for an agent standing on a floor at height
  /// `floor_y` (meters), `resolution` meters per pixel.
  RasterReference(const sim::Scene& scene, const sim::AgentShape& agent, float floor_y, float resolution = 0.01f);
  ~RasterReference();

  /// Shortest walking distance (meters), +inf when unreachable or an
  /// endpoint is farther than 5 pixels from a free pixel.
  float distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const;
  const NavigableSpace& space() const { return *space_; }
  double buildSeconds() const { return build_seconds_; }

 private:
  struct Grids;
  std::shared_ptr<const NavigableSpace> space_;
  double build_seconds_ = 0.0;
  mutable std::mutex mutex_;
  mutable std::map<int, std::unique_ptr<Grids>> grids_;  // per island, built on first use
};

}  // namespace navbench::nav
