#pragma once
// Exact reference for geodesic distances (tests and benchmarks, no OMPL): a
// visibility graph over the convex obstacle corners of each island, with
// exact grid line-of-sight (see GridGeometry.h). Shortest paths in the
// island's free region bend only at those corners, so Dijkstra over the graph
// gives the true any-angle shortest path on the grid.
//
// Thread-safety: const queries are safe from many threads; each island's
// graph is built on first use (guarded by std::call_once).
#include "episodes/Geodesic.h"
#include "episodes/NavigableSpace.h"

#include <memory>
#include <mutex>
#include <vector>

namespace navbench::episodes {

class VisibilityGraph {
 public:
  /// `max_snap_distance` as in GeodesicConfig: endpoints are snapped the same way.
  explicit VisibilityGraph(std::shared_ptr<const NavigableSpace> space, float max_snap_distance = 0.5f);
  ~VisibilityGraph();

  /// Exact shortest path (same conventions as Geodesic::path).
  GeodesicPath path(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const;
  float distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const { return path(from, to).distance; }
  /// Corners and (directed) edges of the graphs built so far.
  size_t cornerCount() const;
  size_t edgeCount() const;

 private:
  struct IslandGraph;
  const IslandGraph& graph(int island) const;

  std::shared_ptr<const NavigableSpace> space_;
  float max_snap_;
  mutable std::vector<std::unique_ptr<IslandGraph>> graphs_;
  std::unique_ptr<std::once_flag[]> once_;
};

}  // namespace navbench::episodes
