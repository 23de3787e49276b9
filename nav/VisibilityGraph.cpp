#include "nav/VisibilityGraph.h"

#include "nav/RegionGeometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace navbench::nav {

using detail::RegionGeometry;
using detail::Vec2;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A* from a to b over corners; `neighbours(u, out)` lists corner u's graph
/// edges (corner index, length).
template <typename Neighbours>
std::vector<Vec2> search(const RegionGeometry& g, const Vec2& a, const Vec2& b, Neighbours&& neighbours) {
  const auto& cs = g.corners();
  const int n = static_cast<int>(cs.size());
  std::vector<double> to_goal(n, kInf), cost(n + 1, kInf);
  std::vector<int> parent(n + 1, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (int i = 0; i < n; ++i) {
    if (g.tangent(i, b) && g.lineOfSight(cs[i].p, b)) to_goal[i] = (cs[i].p - b).norm();
    if (g.tangent(i, a) && g.lineOfSight(a, cs[i].p)) {
      cost[i] = (cs[i].p - a).norm();
      open.push({cost[i] + (cs[i].p - b).norm(), i});
    }
  }
  std::vector<std::pair<int, double>> adj;
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (u == n) break;
    if (f > cost[u] + (cs[u].p - b).norm() + 1e-12) continue;
    if (to_goal[u] < kInf && cost[u] + to_goal[u] < cost[n]) {
      cost[n] = cost[u] + to_goal[u];
      parent[n] = u;
      open.push({cost[n], n});
    }
    neighbours(u, adj);
    for (const auto& [v, w] : adj) {
      if (cost[u] + w < cost[v]) {
        cost[v] = cost[u] + w;
        parent[v] = u;
        open.push({cost[v] + (cs[v].p - b).norm(), v});
      }
    }
  }
  if (parent[n] < 0) return {};
  std::vector<Vec2> rev{b};
  for (int k = parent[n]; k >= 0; k = parent[k]) rev.push_back(cs[k].p);
  rev.push_back(a);
  std::reverse(rev.begin(), rev.end());
  return rev;
}

/// Corner j is a graph neighbour of corner i: each is a tangent point seen
/// from the other, and the segment is free.
bool bitangent(const RegionGeometry& g, int i, int j) {
  const auto& cs = g.corners();
  return g.tangent(i, cs[j].p) && g.tangent(j, cs[i].p) && g.lineOfSight(cs[i].p, cs[j].p);
}

}  // namespace

std::vector<Vec2> detail::visibilityPath(const RegionGeometry& g, const Vec2& a, const Vec2& b) {
  if (g.lineOfSight(a, b)) return {a, b};
  const int n = static_cast<int>(g.corners().size());
  return search(g, a, b, [&](int u, std::vector<std::pair<int, double>>& out) {
    out.clear();
    for (int v = 0; v < n; ++v)
      if (v != u && bitangent(g, u, v)) out.push_back({v, (g.corners()[u].p - g.corners()[v].p).norm()});
  });
}

struct VisibilityGraph::RegionGraph {
  std::vector<std::vector<std::pair<int, double>>> adj;
};

VisibilityGraph::VisibilityGraph(std::shared_ptr<const NavigableSpace> space, float max_snap_distance)
    : space_(std::move(space)), max_snap_(max_snap_distance) {
  geometry_.reserve(space_->regions().size());
  for (const FreeRegion& r : space_->regions()) geometry_.emplace_back(r);
  graphs_.resize(geometry_.size());
  once_ = std::make_unique<std::once_flag[]>(graphs_.size());
}

VisibilityGraph::~VisibilityGraph() = default;

const VisibilityGraph::RegionGraph& VisibilityGraph::graph(int region) const {
  std::call_once(once_[region], [&] {
    auto g = std::make_unique<RegionGraph>();
    const RegionGeometry& geo = geometry_[region];
    const auto& cs = geo.corners();
    g->adj.resize(cs.size());
    for (size_t i = 0; i < cs.size(); ++i)
      for (size_t j = i + 1; j < cs.size(); ++j) {
        if (!bitangent(geo, static_cast<int>(i), static_cast<int>(j))) continue;
        const double w = (cs[i].p - cs[j].p).norm();
        g->adj[i].push_back({static_cast<int>(j), w});
        g->adj[j].push_back({static_cast<int>(i), w});
      }
    graphs_[region] = std::move(g);
  });
  return *graphs_[region];
}

size_t VisibilityGraph::cornerCount() const {
  size_t n = 0;
  for (const auto& g : graphs_)
    if (g) n += g->adj.size();
  return n;
}

size_t VisibilityGraph::edgeCount() const {
  size_t n = 0;
  for (const auto& g : graphs_)
    if (g)
      for (const auto& a : g->adj) n += a.size();
  return n;
}

GeodesicPath VisibilityGraph::path(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const {
  const detail::RegionEndpoints e = detail::resolveRegionEndpoints(*space_, geometry_, from, to, max_snap_);
  if (!e.ok) return {};
  const RegionGeometry& geo = geometry_[e.region];
  const Vec2 a(e.from_snap.x(), e.from_snap.z()), b(e.to_snap.x(), e.to_snap.z());
  if (geo.lineOfSight(a, b)) return detail::makeRegionPath(*space_, geo, e, {a, b});
  const RegionGraph& g = graph(e.region);
  const std::vector<Vec2> p = search(geo, a, b, [&](int u, std::vector<std::pair<int, double>>& out) {
    out = g.adj[u];
  });
  if (p.empty()) return {};
  return detail::makeRegionPath(*space_, geo, e, p);
}

}  // namespace navbench::nav
