#pragma once
// Planar geometry on the closure of one island's cells (internal to nav/):
// the raster reference (RasterReference.h) answers on it at 1 cm.
//
// Coordinates are grid units: u = (x - origin_x) / res, v = (z - origin_z) / res,
// so cell (c, r) is the square [c, c+1) x [r, r+1) and obstacle corners are
// integer points. The free region of an island is the closure of the union of
// its cells: a segment may run along a wall or pass a corner where two cells
// of the island touch diagonally (consistent with 8-connected islands). Every
// point of that region is within half a cell diagonal of a navigable cell
// centre, hence collision-free (see NavigableSpace).
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"

#include <Eigen/Core>

#include <vector>

namespace navbench::nav::detail {

using Vec2 = Eigen::Vector2d;

/// A convex obstacle corner of an island's free region: where shortest paths bend.
struct Corner {
  Vec2 p;          ///< integer grid point
  int sx = 0;      ///< blocked quadrant (+1/-1 in u, v); 0,0 for a pinch (two diagonal blocked cells)
  int sz = 0;
};

/// Read-only view of one island.
class IslandGrid {
 public:
  IslandGrid(const NavigableSpace& space, int island);

  const NavigableSpace& space() const { return *space_; }
  int island() const { return island_; }
  int level() const { return level_; }
  /// True when cell (c, r) belongs to the island (false outside the grid).
  bool free(int c, int r) const {
    return c >= 0 && r >= 0 && c < cols_ && r < rows_ && cells_[static_cast<size_t>(r) * cols_ + c] == island_;
  }
  /// True when point p (grid units) lies in the closure of the island's cells.
  bool pointFree(const Vec2& p) const;
  /// True when the whole segment a-b lies in the island's free region (exact).
  bool lineOfSight(const Vec2& a, const Vec2& b) const;
  /// Convex obstacle corners of the island (computed by the constructor).
  const std::vector<Corner>& corners() const { return corners_; }
  /// Indices of corners inside the closed triangle a, b, c (grid units).
  void cornersInTriangle(const Vec2& a, const Vec2& b, const Vec2& c, std::vector<int>& out) const;
  /// Bounding box of the island in grid units (cells, inclusive-exclusive).
  int minCol() const { return min_c_; }
  int minRow() const { return min_r_; }
  int maxCol() const { return max_c_; }
  int maxRow() const { return max_r_; }

  /// Pulls a collision-free polyline taut within its homotopy class: the
  /// result bends only at obstacle corners and is never longer than the input.
  std::vector<Vec2> tighten(std::vector<Vec2> path) const;
  Vec2 cornerPoint(int k) const { return corners_[static_cast<size_t>(k)].p; }
  /// 8-connected A* over the island's cells from the cell of a to that of b
  /// (fallback topology when no roadmap route exists); returns the polyline
  /// a, cell centres..., b, or empty when not connected (never for one island).
  std::vector<Vec2> gridSearch(const Vec2& a, const Vec2& b) const;

  Vec2 toGrid(const Eigen::Vector3f& p) const;
  /// World point of grid point g on the floor of this island.
  Eigen::Vector3f toWorld(const Vec2& g) const;

 private:
  const NavigableSpace* space_;
  int island_;
  int level_;
  int cols_, rows_;
  const int32_t* cells_;
  int min_c_, min_r_, max_c_, max_r_;
  std::vector<Corner> corners_;
  // Bucket index over corners.
  static constexpr int kBucket = 16;
  int bcols_ = 0, brows_ = 0;
  std::vector<std::vector<int>> buckets_;
};

/// Query endpoints resolved onto one island.
struct Endpoints {
  bool ok = false;                    ///< false: unreachable (off the map or different islands)
  int island = -1;
  Eigen::Vector3f from, to;           ///< the caller's points
  Eigen::Vector3f from_snap, to_snap; ///< on the island
};

/// Snaps both endpoints (within max_snap meters) and checks they share an island.
Endpoints resolveEndpoints(const NavigableSpace& space, const Eigen::Vector3f& from, const Eigen::Vector3f& to,
                           float max_snap);

/// Builds the world polyline from the caller's endpoints, the grid path between
/// the snapped ones, and its 3-D length.
GeodesicPath makePath(const IslandGrid& grid, const Endpoints& e, const std::vector<Vec2>& grid_path);

}  // namespace navbench::nav::detail
