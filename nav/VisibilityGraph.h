#pragma once
// Exact reference for geodesic distances (tests, benchmarks and the
// geodesic's fallback; no OMPL): a visibility graph over the reflex corners
// of each free region (FreeSpace.h), with exact segment-in-region tests.
// Shortest paths in a polygonal region bend only at those corners, so
// Dijkstra over the graph gives the true shortest path in that region.
//
// Thread-safety: const queries are safe from many threads; each region's
// graph is built on first use (guarded by std::call_once).
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"

#include <memory>
#include <mutex>
#include <vector>

namespace navbench::nav {

namespace detail {
class RegionGeometry;
/// Shortest path from a to b (both in `region`) over its corners, edges
/// found on the fly: exact, O(corners^2) line-of-sight tests at worst. Empty
/// when b cannot be reached.
std::vector<Eigen::Vector2d> visibilityPath(const RegionGeometry& region, const Eigen::Vector2d& a,
                                            const Eigen::Vector2d& b);
}  // namespace detail

class VisibilityGraph {
 public:
  /// `max_snap_distance` as in GeodesicConfig: endpoints are resolved the same way.
  explicit VisibilityGraph(std::shared_ptr<const NavigableSpace> space, float max_snap_distance = 0.5f);
  ~VisibilityGraph();

  /// Exact shortest path (same conventions as Geodesic::path).
  GeodesicPath path(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const;
  float distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const { return path(from, to).distance; }
  /// Corners and (directed) edges of the graphs built so far.
  size_t cornerCount() const;
  size_t edgeCount() const;

 private:
  struct RegionGraph;
  const RegionGraph& graph(int region) const;

  std::shared_ptr<const NavigableSpace> space_;
  float max_snap_;
  std::vector<detail::RegionGeometry> geometry_;
  mutable std::vector<std::unique_ptr<RegionGraph>> graphs_;
  std::unique_ptr<std::once_flag[]> once_;
};

}  // namespace navbench::nav
