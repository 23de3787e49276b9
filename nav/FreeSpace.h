#pragma once
// The exact free space of the agent's centre: polygons in the floor plane,
// one FreeRegion per connected piece, built once with the NavigableSpace.
//
// For an island whose floor is flat (every cell within kFlatTolerance of one
// height h), the region comes from the mesh itself, not from the grid: the
// floor is the union of the walkable triangles at h, the obstacles are every
// triangle crossing the body's height band (h + max_climb, h + height), each
// grown by exactly the agent radius (Minkowski sum with a disc, the disc a
// 32-gon circumscribing it, so the region is never wider than the truth and
// at most 0.5% of an arc's length longer around a corner), and the region is
// floor minus grown obstacles (Clipper, 10 micrometre integer grid).
// Passages 2r + 1 cm wide stay open even when the conservative 5 cm grid has
// no cell in them, so several grid islands can share one region.
//
// Islands that are not flat (ramps, stairs) and hand-built mask spaces have
// no mesh slice: their region is the closure of their cells (exact = false).
//
// Frame: x/z world coordinates in meters, stored as (x, z) vectors.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace navbench::sim {
struct Scene;
}

namespace navbench::nav {

class NavigableSpace;

/// One closed boundary loop, free space on its left: an outer ring runs
/// counter-clockwise in (x, z), a hole clockwise. No repeated last vertex.
using Ring = std::vector<Eigen::Vector2d>;

/// A connected piece of free space on one level.
struct FreeRegion {
  int level = -1;       ///< index into NavigableSpace::levels()
  bool exact = false;   ///< true: sliced from the mesh; false: closure of navigable cells
  float floor_y = 0.f;  ///< meters: the floor height of an exact region (NaN for cell regions)
  std::vector<Ring> rings;  ///< rings[0] is the outer boundary, the rest are holes
};

/// Regions of a space and which region each island lies in.
struct FreeSpace {
  std::vector<FreeRegion> regions;
  std::vector<int> island_region;  ///< per island id: index into regions
};

/// Islands whose cells' floors span at most this much (meters) count as flat.
constexpr float kFlatTolerance = 0.05f;

/// Builds the free space of every island of `space`; `scene` is the geometry
/// the space was built from, or null for a mask space (cell regions only).
FreeSpace buildFreeSpace(const sim::Scene* scene, const NavigableSpace& space);

/// Signed area of a ring (m^2): positive when counter-clockwise in (x, z).
double ringArea(const Ring& ring);

/// The part of triangle (a, b, c) with y in [lo, hi], projected to (x, z):
/// a convex polygon, possibly degenerate (a vertical wall gives a segment);
/// empty when the triangle misses the band.
std::vector<Eigen::Vector2d> sliceTriangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                           const Eigen::Vector3f& c, float lo, float hi);

}  // namespace navbench::nav
