#pragma once
// Geodesic (shortest collision-free walking) distance and path between two
// points of a NavigableSpace, computed with OMPL.
//
// Geometry: the exact free space of the agent's centre (FreeSpace.h): the
// mesh slice through the body's height band, grown by exactly the agent
// radius, one polygonal region per connected piece. The conservative 5 cm
// cells serve only for sampling milestones.
//
// Preparation (constructor, once per scene): for every region, an OMPL PRM*
// roadmap on a RealVectorStateSpace(2) whose validity checker is
// point-in-region and whose motion validator is an exact segment-in-region
// test. Its milestones are one point just off each grown obstacle corner (so
// narrow gaps are never missed) plus seeded uniform samples; every pair of
// corner milestones in sight of each other is linked too (their visibility
// graph), and the roadmap is frozen into an immutable graph. A query
// attaches both endpoints to nearby visible milestones, finds the shortest
// roadmap route (which fixes the way around every obstacle) and pulls it
// taut against the region's reflex vertices: the any-angle shortest path of
// that homotopy class, which matches the full visibility graph
// (VisibilityGraph.h) to within 0.5% at worst on the test homes (bench
// geodesic). Never shorter than the straight line; paths hug obstacles at
// exactly the agent radius (the capsule of sim::CollisionWorld).
//
// Thread-safety: a Geodesic is immutable after construction; path() and
// distance() are const and safe to call from many threads at once (no OMPL
// object is touched by a query; per-query scratch lives on the caller's stack).
// Determinism: the same space and config give the same roadmap and the same
// answers, on every thread count.
#include "nav/NavigableSpace.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace navbench::nav {

/// Result of a geodesic query.
struct GeodesicPath {
  /// Walking distance in meters: the 3-D length of `points`. +inf when no
  /// path exists (different regions or levels, or an endpoint farther than
  /// max_snap_distance from the navigable space).
  float distance = std::numeric_limits<float>::infinity();
  /// Polyline on the floor (meters, world frame), from the query's `from` to
  /// its `to`. When an endpoint lies outside the free space (in a wall) the
  /// polyline starts/ends with a short leg to the nearest navigable cell.
  /// Empty when unreachable; one point when from == to.
  std::vector<Eigen::Vector3f> points;

  bool reachable() const { return distance < std::numeric_limits<float>::infinity(); }
};

/// Preparation settings.
struct GeodesicConfig {
  float roadmap_density = 20.0f;       ///< PRM* random milestones per m^2 of region area (plus one per grown corner)
  int min_roadmap_vertices = 8;        ///< at least this many milestones per region that gets a roadmap
  int max_roadmap_vertices = 3000;     ///< per region cap on random milestones (corners come on top)
  int connect_neighbors = 16;          ///< nearest milestones tried when attaching a query endpoint
  float max_snap_distance = 0.5f;      ///< meters: farther endpoints are unreachable (+inf)
  uint64_t seed = 1;                   ///< seeds the roadmap sampler (same seed -> same answers)
};

class Geodesic {
 public:
  /// Prepares roadmaps for every free region of `space` (see the file comment).
  explicit Geodesic(std::shared_ptr<const NavigableSpace> space, GeodesicConfig config = {});
  ~Geodesic();
  Geodesic(const Geodesic&) = delete;
  Geodesic& operator=(const Geodesic&) = delete;

  /// Shortest walking path from `from` to `to` (feet positions on the floor,
  /// meters). Endpoints are snapped to the nearest navigable point on their
  /// level when they are off the map by at most max_snap_distance. Throws
  /// navbench::Error when a coordinate is NaN or infinite.
  GeodesicPath path(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const;
  /// path(from, to).distance: meters, +inf when unreachable.
  float distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const;

  const NavigableSpace& space() const { return *space_; }
  std::shared_ptr<const NavigableSpace> sharedSpace() const { return space_; }
  const GeodesicConfig& config() const { return config_; }
  /// Wall time the constructor took, seconds.
  double prepareSeconds() const { return prepare_seconds_; }
  /// Milestones over all roadmaps.
  size_t roadmapVertices() const;
  /// Roadmap edges over all roadmaps.
  size_t roadmapEdges() const;

 private:
  struct Impl;
  std::shared_ptr<const NavigableSpace> space_;
  GeodesicConfig config_;
  double prepare_seconds_ = 0.0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace navbench::nav
