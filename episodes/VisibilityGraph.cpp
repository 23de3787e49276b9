#include "episodes/VisibilityGraph.h"

#include "episodes/GridGeometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace navbench::episodes {

using detail::Corner;
using detail::IslandGrid;
using detail::Vec2;

namespace {

/// A path can bend at corner c coming from (or going to) p only when the
/// blocked cell lies on one side of the line p-c (c is a tangent point).
bool tangent(const Corner& c, const Vec2& p) {
  if (c.sx == 0 && c.sz == 0) return true;  // pinch
  const Vec2 d = c.p - p;
  return (d.x() * c.sx) * (d.y() * c.sz) <= 0.0;
}

}  // namespace

struct VisibilityGraph::IslandGraph {
  explicit IslandGraph(const NavigableSpace& space, int island) : grid(space, island) {
    const auto& cs = grid.corners();
    adj.resize(cs.size());
    for (size_t i = 0; i < cs.size(); ++i) {
      for (size_t j = i + 1; j < cs.size(); ++j) {
        if (!tangent(cs[i], cs[j].p) || !tangent(cs[j], cs[i].p)) continue;
        if (!grid.lineOfSight(cs[i].p, cs[j].p)) continue;
        const double w = (cs[i].p - cs[j].p).norm();
        adj[i].push_back({static_cast<int>(j), w});
        adj[j].push_back({static_cast<int>(i), w});
      }
    }
  }
  IslandGrid grid;
  std::vector<std::vector<std::pair<int, double>>> adj;
};

VisibilityGraph::VisibilityGraph(std::shared_ptr<const NavigableSpace> space, float max_snap_distance)
    : space_(std::move(space)), max_snap_(max_snap_distance) {
  graphs_.resize(space_->islands().size());
  once_ = std::make_unique<std::once_flag[]>(graphs_.size());
}

VisibilityGraph::~VisibilityGraph() = default;

const VisibilityGraph::IslandGraph& VisibilityGraph::graph(int island) const {
  std::call_once(once_[island], [&] { graphs_[island] = std::make_unique<IslandGraph>(*space_, island); });
  return *graphs_[island];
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
  const detail::Endpoints e = detail::resolveEndpoints(*space_, from, to, max_snap_);
  if (!e.ok) return {};
  const IslandGraph& g = graph(e.island);
  const IslandGrid& grid = g.grid;
  const Vec2 a = grid.toGrid(e.from_snap), b = grid.toGrid(e.to_snap);
  if (grid.lineOfSight(a, b)) return detail::makePath(grid, e, {a, b});

  const auto& cs = grid.corners();
  const int n = static_cast<int>(cs.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> to_goal(n, kInf), cost(n + 1, kInf);
  std::vector<int> parent(n + 1, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (int i = 0; i < n; ++i) {
    if (tangent(cs[i], b) && grid.lineOfSight(cs[i].p, b)) to_goal[i] = (cs[i].p - b).norm();
    if (tangent(cs[i], a) && grid.lineOfSight(a, cs[i].p)) {
      cost[i] = (cs[i].p - a).norm();
      open.push({cost[i] + (cs[i].p - b).norm(), i});
    }
  }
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
    for (const auto& [v, w] : g.adj[u]) {
      if (cost[u] + w < cost[v]) {
        cost[v] = cost[u] + w;
        parent[v] = u;
        open.push({cost[v] + (cs[v].p - b).norm(), v});
      }
    }
  }
  if (parent[n] < 0) return {};  // cannot happen within one island
  std::vector<Vec2> rev{b};
  for (int k = parent[n]; k >= 0; k = parent[k]) rev.push_back(cs[k].p);
  rev.push_back(a);
  std::reverse(rev.begin(), rev.end());
  return detail::makePath(grid, e, rev);
}

}  // namespace navbench::episodes
