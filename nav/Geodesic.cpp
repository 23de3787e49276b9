// OMPL is used only in this file.
#include "nav/Geodesic.h"

#include "nav/RegionGeometry.h"
#include "nav/VisibilityGraph.h"
#include "core/Error.h"
#include "core/SeededRng.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <cmath>
#include <mutex>
#include <numeric>
#include <queue>

namespace navbench::nav {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using detail::RegionCorner;
using detail::RegionGeometry;
using detail::Vec2;

namespace {

const double* values(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

/// Motion validity = exact segment-in-region test (no sampling resolution).
class LineOfSightValidator : public ob::MotionValidator {
 public:
  LineOfSightValidator(const ob::SpaceInformationPtr& si, const RegionGeometry* region)
      : ob::MotionValidator(si), region_(region) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const double *a = values(s1), *b = values(s2);
    return region_->lineOfSight(Vec2(a[0], a[1]), Vec2(b[0], b[1]));
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (last.first) si_->copyState(last.first, s1);
      last.second = 0.0;
    }
    return ok;
  }

 private:
  const RegionGeometry* region_;
};

/// Milestones drawn uniformly over the region's navigable cells from a
/// seeded engine, so the roadmap (and every answer) is reproducible.
class CellSampler : public ob::ValidStateSampler {
 public:
  CellSampler(const ob::SpaceInformation* si, const RegionGeometry* region, const std::vector<Vec2>* cells,
              double cell, uint64_t seed)
      : ob::ValidStateSampler(si), region_(region), cells_(cells), cell_(cell), rng_(seed) {
    name_ = "navbench_cells";
  }
  bool sample(ob::State* state) override {
    const Vec2& c = (*cells_)[uniformIndex(rng_, cells_->size())];
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    v[0] = c.x() + uniform01(rng_) * cell_;
    v[1] = c.y() + uniform01(rng_) * cell_;
    return true;
  }
  bool sampleNear(ob::State* state, const ob::State* near, double distance) override {
    const double* n = values(near);
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int attempt = 0; attempt < 100; ++attempt) {
      v[0] = n[0] + (2 * uniform01(rng_) - 1) * distance;
      v[1] = n[1] + (2 * uniform01(rng_) - 1) * distance;
      if (region_->pointFree(Vec2(v[0], v[1]))) return true;
    }
    return false;
  }

 private:
  const RegionGeometry* region_;
  const std::vector<Vec2>* cells_;  // min corners of the cells, meters
  double cell_;
  std::mt19937_64 rng_;
};

/// PRM* that also accepts chosen milestones: the region's reflex corners, so
/// every narrow passage between obstacles is in the roadmap (uniform samples
/// alone miss gaps a few centimetres wide and then pick a longer way round).
class CornerPRMstar : public og::PRMstar {
 public:
  using og::PRMstar::PRMstar;
  void addCorner(const ob::State* s) { addMilestone(si_->cloneState(s)); }
};

void quietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

// Corner milestones closer than this (meters) along a ring to the previous
// one are skipped: a grown corner is an arc of many reflex vertices, and one
// milestone per arc fixes the topology (the taut-path step uses them all).
constexpr double kCornerSpacing = 0.05;
// Meters between a corner milestone and its reflex vertex.
constexpr double kCornerOffset = 0.01;

/// One region: its exact geometry and a frozen roadmap (CSR graph, meters)
/// plus a bucket index over the milestones.
struct RegionRoadmap {
  const RegionGeometry* geometry = nullptr;
  std::vector<Vec2> nodes;
  std::vector<uint32_t> offsets{0};
  std::vector<uint32_t> targets;
  std::vector<float> weights;
  std::vector<int32_t> component;
  double bucket = 0.4;  // meters per bucket
  Vec2 origin = Vec2::Zero();
  int b_cols = 1, b_rows = 1;
  std::vector<std::vector<uint32_t>> buckets;

  void index() {
    origin = geometry->min();
    b_cols = static_cast<int>((geometry->max().x() - origin.x()) / bucket) + 1;
    b_rows = static_cast<int>((geometry->max().y() - origin.y()) / bucket) + 1;
    buckets.assign(static_cast<size_t>(b_cols) * b_rows, {});
    for (uint32_t i = 0; i < nodes.size(); ++i) buckets[bucketOf(nodes[i])].push_back(i);
    // Components, so a query between unconnected parts falls back at once.
    component.assign(nodes.size(), -1);
    int next = 0;
    std::vector<uint32_t> stack;
    for (uint32_t s = 0; s < nodes.size(); ++s) {
      if (component[s] >= 0) continue;
      component[s] = next;
      stack.assign(1, s);
      while (!stack.empty()) {
        const uint32_t u = stack.back();
        stack.pop_back();
        for (uint32_t k = offsets[u]; k < offsets[u + 1]; ++k)
          if (component[targets[k]] < 0) {
            component[targets[k]] = next;
            stack.push_back(targets[k]);
          }
      }
      ++next;
    }
  }
  int bucketCol(double x) const { return std::clamp(static_cast<int>((x - origin.x()) / bucket), 0, b_cols - 1); }
  int bucketRow(double z) const { return std::clamp(static_cast<int>((z - origin.y()) / bucket), 0, b_rows - 1); }
  size_t bucketOf(const Vec2& p) const { return static_cast<size_t>(bucketRow(p.y())) * b_cols + bucketCol(p.x()); }

  /// Milestones visible from p among the k nearest, with distances.
  void attach(const Vec2& p, int k, std::vector<std::pair<uint32_t, double>>& out) const {
    out.clear();
    if (nodes.empty()) return;
    const int bc = bucketCol(p.x()), br = bucketRow(p.y());
    std::vector<std::pair<double, uint32_t>> cand;
    const int max_ring = std::max(b_cols, b_rows);
    for (int ring = 0; ring <= max_ring; ++ring) {
      for (int r = br - ring; r <= br + ring; ++r) {
        if (r < 0 || r >= b_rows) continue;
        const bool edge = r == br - ring || r == br + ring;
        for (int c = bc - ring; c <= bc + ring; c += (edge || ring == 0) ? 1 : 2 * ring) {
          if (c < 0 || c >= b_cols) continue;
          for (uint32_t i : buckets[static_cast<size_t>(r) * b_cols + c]) cand.push_back({(nodes[i] - p).norm(), i});
        }
      }
      // Enough candidates, and none unseen can be nearer than the k-th.
      if (static_cast<int>(cand.size()) >= k) {
        std::nth_element(cand.begin(), cand.begin() + (k - 1), cand.end());
        if (cand[k - 1].first <= ring * bucket) break;
      }
    }
    std::sort(cand.begin(), cand.end());
    if (static_cast<int>(cand.size()) > k) cand.resize(k);
    for (const auto& [d, i] : cand)
      if (geometry->lineOfSight(p, nodes[i])) out.push_back({i, d});
  }
};

}  // namespace

struct Geodesic::Impl {
  std::vector<RegionGeometry> geometry;
  std::vector<RegionRoadmap> roadmaps;
};

Geodesic::Geodesic(std::shared_ptr<const NavigableSpace> space, GeodesicConfig config)
    : space_(std::move(space)), config_(config), impl_(std::make_unique<Impl>()) {
  if (!space_) fail("geodesic: no navigable space");
  if (!(config_.roadmap_density >= 0.0f) || config_.connect_neighbors < 1 || !(config_.max_snap_distance >= 0.0f))
    fail("geodesic: bad config (roadmap_density {}, connect_neighbors {}, max_snap_distance {})",
         config_.roadmap_density, config_.connect_neighbors, config_.max_snap_distance);
  quietOmpl();
  const auto t0 = std::chrono::steady_clock::now();
  const NavigableSpace& s = *space_;
  const size_t n_regions = s.regions().size();
  impl_->geometry.reserve(n_regions);
  for (const FreeRegion& r : s.regions()) impl_->geometry.emplace_back(r);
  // Cells per region, for the sampler (min corners, meters).
  std::vector<std::vector<Vec2>> cells(n_regions);
  const double res = s.resolution();
  for (const Island& island : s.islands())
    for (int32_t ci : s.islandCells(island.id))
      cells[s.regionOfIsland(island.id)].emplace_back(s.originX() + (ci % s.cols()) * res,
                                                       s.originZ() + (ci / s.cols()) * res);
  impl_->roadmaps.resize(n_regions);
  for (size_t ri = 0; ri < n_regions; ++ri) {
    RegionRoadmap& rm = impl_->roadmaps[ri];
    const RegionGeometry* region = &impl_->geometry[ri];
    rm.geometry = region;
    // Corner milestones just off the reflex vertices, on their free side
    // (the taut-path step snaps to the exact vertices later).
    std::vector<Vec2> corner_points;
    {
      Vec2 last(std::numeric_limits<double>::infinity(), 0.0);
      const auto& corners = region->corners();
      for (size_t k = 0; k < corners.size(); ++k) {
        if ((corners[k].p - last).norm() < kCornerSpacing) continue;
        last = corners[k].p;
        // 1 cm out, so edges may leave the milestone in near-tangent
        // directions without grazing its own arc (a hair out in a passage
        // narrower than that).
        Vec2 q = corners[k].p + kCornerOffset * corners[k].inward;
        if (!region->pointFree(q) || !region->lineOfSight(corners[k].p, q)) q = corners[k].p + 1e-4 * corners[k].inward;
        corner_points.push_back(q);
      }
    }
    std::set<std::pair<double, double>> corner_milestones;  // their jittered states
    const double area = region->area();
    const double want = std::clamp<double>(config_.roadmap_density * area, config_.min_roadmap_vertices,
                                           config_.max_roadmap_vertices);
    const unsigned target = static_cast<unsigned>(std::min<double>(want, cells[ri].size())) +
                            static_cast<unsigned>(corner_points.size());
    // Tiny regions (a few cells) are answered by the visibility search below.
    if (target >= 2 && cells[ri].size() >= 4) {
      auto state_space = std::make_shared<ob::RealVectorStateSpace>(2);
      ob::RealVectorBounds bounds(2);
      bounds.setLow(0, region->min().x());
      bounds.setHigh(0, region->max().x());
      bounds.setLow(1, region->min().y());
      bounds.setHigh(1, region->max().y());
      state_space->setBounds(bounds);
      auto si = std::make_shared<ob::SpaceInformation>(state_space);
      si->setStateValidityChecker([region](const ob::State* st) {
        const double* v = values(st);
        return region->pointFree(Vec2(v[0], v[1]));
      });
      si->setMotionValidator(std::make_shared<LineOfSightValidator>(si, region));
      const uint64_t seed = config_.seed ^ (0x9E3779B97F4A7C15ull * (static_cast<uint64_t>(ri) + 1));
      const std::vector<Vec2>* region_cells = &cells[ri];
      si->setValidStateSamplerAllocator([region, region_cells, res, seed](const ob::SpaceInformation* info) {
        return std::make_shared<CellSampler>(info, region, region_cells, res, seed);
      });
      si->setup();
      CornerPRMstar prm(si);
      prm.setProblemDefinition(std::make_shared<ob::ProblemDefinition>(si));
      prm.setup();
      {
        // A tiny seeded jitter: no two milestone distances tie, so OMPL's
        // nearest neighbours (GNAT) give the same roadmap on every run.
        std::mt19937_64 jitter(seed ^ 0xC0FFEEull);
        ob::State* st = si->allocState();
        for (const Vec2& p : corner_points) {
          double* v = st->as<ob::RealVectorStateSpace::StateType>()->values;
          v[0] = p.x() + (uniform01(jitter) - 0.5) * 1e-6;
          v[1] = p.y() + (uniform01(jitter) - 0.5) * 1e-6;
          if (region->pointFree(Vec2(v[0], v[1]))) {
            prm.addCorner(st);
            corner_milestones.insert({v[0], v[1]});
          }
        }
        si->freeState(st);
      }
      // A milestone count, not a time budget: the roadmap is the same on every machine.
      prm.growRoadmap(ob::PlannerTerminationCondition([&] { return prm.milestoneCount() >= target; }));
      ob::PlannerData data(si);
      prm.getPlannerData(data);
      const unsigned n = data.numVertices();
      rm.nodes.resize(n);
      for (unsigned i = 0; i < n; ++i) {
        const double* v = values(data.getVertex(i).getState());
        rm.nodes[i] = Vec2(v[0], v[1]);
      }
      // PlannerData edges may be one-directional: symmetrise.
      std::vector<std::vector<std::pair<uint32_t, float>>> adj(n);
      std::vector<unsigned> out;
      for (unsigned i = 0; i < n; ++i) {
        data.getEdges(i, out);
        for (unsigned j : out) {
          const float w = static_cast<float>((rm.nodes[i] - rm.nodes[j]).norm());
          adj[i].push_back({j, w});
          adj[j].push_back({i, w});
        }
      }
      // PRM* links each milestone to its nearest neighbours only; between
      // corner milestones (one per grown corner's arc) the roadmap also gets
      // every visible edge, so the route it finds round the obstacles is the
      // shortest one, not only a nearby one (the taut-path step then puts
      // each bend on the exact arc vertex).
      std::vector<uint32_t> corner_nodes;
      for (unsigned i = 0; i < n; ++i)
        if (corner_milestones.count({rm.nodes[i].x(), rm.nodes[i].y()})) corner_nodes.push_back(i);
      for (size_t a = 0; a < corner_nodes.size(); ++a) {
        for (size_t b = a + 1; b < corner_nodes.size(); ++b) {
          const uint32_t ni = corner_nodes[a], nj = corner_nodes[b];
          if (!region->lineOfSight(rm.nodes[ni], rm.nodes[nj])) continue;
          const float w = static_cast<float>((rm.nodes[ni] - rm.nodes[nj]).norm());
          adj[ni].push_back({nj, w});
          adj[nj].push_back({ni, w});
        }
      }
      for (auto& a : adj) {
        std::sort(a.begin(), a.end());
        a.erase(std::unique(a.begin(), a.end(), [](const auto& x, const auto& y) { return x.first == y.first; }),
                a.end());
        for (const auto& [j, w] : a) {
          rm.targets.push_back(j);
          rm.weights.push_back(w);
        }
        rm.offsets.push_back(static_cast<uint32_t>(rm.targets.size()));
      }
    }
    rm.index();
  }
  prepare_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Geodesic::~Geodesic() = default;

size_t Geodesic::roadmapVertices() const {
  size_t n = 0;
  for (const auto& r : impl_->roadmaps) n += r.nodes.size();
  return n;
}

size_t Geodesic::roadmapEdges() const {
  size_t n = 0;
  for (const auto& r : impl_->roadmaps) n += r.targets.size();
  return n;
}

float Geodesic::distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const {
  return path(from, to).distance;
}

GeodesicPath Geodesic::path(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const {
  const detail::RegionEndpoints e =
      detail::resolveRegionEndpoints(*space_, impl_->geometry, from, to, config_.max_snap_distance);
  if (!e.ok) return {};
  const RegionRoadmap& rm = impl_->roadmaps[e.region];
  const RegionGeometry& region = *rm.geometry;
  const Vec2 a(e.from_snap.x(), e.from_snap.z()), b(e.to_snap.x(), e.to_snap.z());
  if (region.lineOfSight(a, b)) return detail::makeRegionPath(*space_, region, e, {a, b});

  // Route over the frozen roadmap: A* from a's visible milestones to b's.
  std::vector<Vec2> route;
  std::vector<std::pair<uint32_t, double>> from_a, to_b;
  rm.attach(a, config_.connect_neighbors, from_a);
  rm.attach(b, config_.connect_neighbors, to_b);
  bool shared_component = false;
  for (const auto& x : from_a)
    for (const auto& y : to_b) shared_component |= rm.component[x.first] == rm.component[y.first];
  if (shared_component) {
    const size_t n = rm.nodes.size();
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> cost(n + 1, kInf), to_goal(n, kInf);
    std::vector<int32_t> parent(n + 1, -1);
    for (const auto& [i, d] : to_b) to_goal[i] = d;
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    for (const auto& [i, d] : from_a) {
      cost[i] = d;
      open.push({d + (rm.nodes[i] - b).norm(), i});
    }
    while (!open.empty()) {
      const auto [f, u] = open.top();
      open.pop();
      if (u == n) break;
      if (f > cost[u] + (rm.nodes[u] - b).norm() + 1e-9) continue;
      if (to_goal[u] < kInf && cost[u] + to_goal[u] < cost[n]) {
        cost[n] = cost[u] + to_goal[u];
        parent[n] = static_cast<int32_t>(u);
        open.push({cost[n], static_cast<uint32_t>(n)});
      }
      for (uint32_t k = rm.offsets[u]; k < rm.offsets[u + 1]; ++k) {
        const uint32_t v = rm.targets[k];
        const double c = cost[u] + rm.weights[k];
        if (c < cost[v]) {
          cost[v] = c;
          parent[v] = static_cast<int32_t>(u);
          open.push({c + (rm.nodes[v] - b).norm(), v});
        }
      }
    }
    if (parent[n] >= 0) {
      route.push_back(b);
      for (int32_t k = parent[n]; k >= 0; k = parent[k]) route.push_back(rm.nodes[k]);
      route.push_back(a);
      std::reverse(route.begin(), route.end());
    }
  }
  // No roadmap route (tiny region, unconnected roadmap parts): the exact
  // visibility search over every corner, slower but complete.
  if (route.empty()) route = detail::visibilityPath(region, a, b);
  if (route.empty()) return {};
  return detail::makeRegionPath(*space_, region, e, region.tighten(std::move(route)));
}

}  // namespace navbench::nav
