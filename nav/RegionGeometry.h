#pragma once
// Exact planar queries on one FreeRegion (internal to nav/): point in region,
// segment in region, the region's reflex vertices (where shortest paths bend)
// and taut paths. Shared by the OMPL geodesic and the visibility graph.
//
// The region is closed: a segment may run along its boundary or touch a
// reflex vertex. Coordinates are (x, z) meters. Immutable after construction;
// const queries are thread-safe.
#include "nav/FreeSpace.h"

#include <Eigen/Core>

#include <vector>

namespace navbench::nav::detail {

using Vec2 = Eigen::Vector2d;

/// A reflex vertex of the region's boundary (a convex corner of the grown
/// obstacles), with its ring neighbours for tangency tests.
struct RegionCorner {
  Vec2 p, prev, next;
  Vec2 inward;  ///< unit vector into the free side (bisector of the edges' left normals)
};

class RegionGeometry {
 public:
  explicit RegionGeometry(const FreeRegion& region);

  /// Points closer than this (meters) to the boundary count as on it.
  static constexpr double kEps = 1e-7;

  const FreeRegion& region() const { return *region_; }
  /// True when p lies in the closed region.
  bool pointFree(const Vec2& p) const;
  /// True when the whole segment a-b lies in the closed region.
  bool lineOfSight(const Vec2& a, const Vec2& b) const;
  const std::vector<RegionCorner>& corners() const { return corners_; }
  Vec2 cornerPoint(int k) const { return corners_[static_cast<size_t>(k)].p; }
  /// Indices of corners inside the closed triangle a, b, c.
  void cornersInTriangle(const Vec2& a, const Vec2& b, const Vec2& c, std::vector<int>& out) const;
  /// True when a path arriving from (or leaving to) q may bend at corner k:
  /// both of its boundary neighbours lie on one side of the line q-corner.
  bool tangent(int k, const Vec2& q) const;
  /// Shortest path in the homotopy class of `path` (see Tighten.h).
  std::vector<Vec2> tighten(std::vector<Vec2> path) const;
  /// Bounding box of the region.
  const Vec2& min() const { return min_; }
  const Vec2& max() const { return max_; }
  double area() const { return area_; }

 private:
  struct Edge {
    Vec2 a, b;
  };
  int col(double x) const;
  int row(double z) const;
  const std::vector<int>& bucket(int c, int r) const { return edge_buckets_[static_cast<size_t>(r) * cols_ + c]; }

  const FreeRegion* region_;
  std::vector<Edge> edges_;
  std::vector<RegionCorner> corners_;
  Vec2 min_, max_;
  double area_ = 0.0;
  double cell_ = 0.25;  // bucket size, meters
  int cols_ = 1, rows_ = 1;
  std::vector<std::vector<int>> edge_buckets_;
  std::vector<std::vector<int>> corner_buckets_;
};

}  // namespace navbench::nav::detail

namespace navbench::nav {
class NavigableSpace;
struct GeodesicPath;
}

namespace navbench::nav::detail {

/// Query endpoints resolved into one region.
struct RegionEndpoints {
  bool ok = false;                    ///< false: unreachable (off the map or different regions)
  int region = -1;
  Eigen::Vector3f from, to;           ///< the caller's points
  Eigen::Vector3f from_snap, to_snap; ///< inside the region, y on the floor
};

/// A point inside its region is used as it is (its y set to the floor); one
/// outside every region is snapped to the nearest navigable cell within
/// `max_snap` meters (the path then starts with that short leg). Throws
/// navbench::Error when a point is not finite.
RegionEndpoints resolveRegionEndpoints(const NavigableSpace& space, const std::vector<RegionGeometry>& regions,
                                       const Eigen::Vector3f& from, const Eigen::Vector3f& to, float max_snap);

/// The world polyline (and its 3-D length) from the caller's endpoints and a
/// path between the resolved ones.
GeodesicPath makeRegionPath(const NavigableSpace& space, const RegionGeometry& region, const RegionEndpoints& e,
                            const std::vector<Vec2>& path);

}  // namespace navbench::nav::detail
