#pragma once
// An independent reference for geodesic distances (tests and `navbench bench
// geodesic`), sharing nothing with the exact free space or the geodesic but
// the definition of what the body touches (sliceTriangle):
//  - the mesh slice is rasterized at a fine resolution (1 cm by default) with
//    OpenCV: obstacle pixels are those the body band's triangles cover, floor
//    pixels those the walkable triangles at the floor height cover;
//  - a pixel is free when it is floor and the exact Euclidean distance
//    transform to the nearest obstacle pixel, less half a pixel (where the
//    obstacle's edge lies on average), is at least the agent radius;
//  - a path is the 8-connected A* over free pixels pulled taut against the
//    pixels' corners (the any-angle shortest path of its homotopy class).
//    The grid metric may pick the wrong way round an obstacle when two ways
//    are within a few percent, so a caller may also hand in a route to try
//    (e.g. the geodesic under test): its bends are pushed 2 pixels off the
//    obstacles and, when every leg is free on the raster, it is pulled taut
//    there too. The answer is the shorter of the two: the raster decides
//    every length; the hint only proposes a way round.
// It assumes a flat floor at the height it was built for. Tens of ms per
// query on a home at 1 cm: meant for hundreds of queries, not millions.
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "sim/CollisionWorld.h"
#include "sim/Scene.h"

#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace navbench::nav {

class RasterReference {
 public:
  /// Rasterizes `scene` for an agent standing on a floor at height
  /// `floor_y` (meters), `resolution` meters per pixel.
  RasterReference(const sim::Scene& scene, const sim::AgentShape& agent, float floor_y, float resolution = 0.01f);
  ~RasterReference();

  /// Shortest walking distance (meters), +inf when unreachable or an
  /// endpoint is farther than 5 pixels from a free pixel.
  float distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to,
                 const std::vector<Eigen::Vector3f>& hint = {}) const;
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
