// OMPL is used only in this file.
#include "episodes/Geodesic.h"

#include "episodes/GridGeometry.h"
#include "sim/Error.h"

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
#include <cmath>
#include <mutex>
#include <numeric>
#include <queue>

namespace navbench::episodes {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using detail::IslandGrid;
using detail::Vec2;

namespace {

const double* values(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

/// Motion validity = exact line of sight on the island (no sampling resolution).
class LineOfSightValidator : public ob::MotionValidator {
 public:
  LineOfSightValidator(const ob::SpaceInformationPtr& si, const IslandGrid* grid)
      : ob::MotionValidator(si), grid_(grid) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const double *a = values(s1), *b = values(s2);
    return grid_->lineOfSight(Vec2(a[0], a[1]), Vec2(b[0], b[1]));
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
  const IslandGrid* grid_;
};

/// Milestones drawn uniformly over the island's cells from a seeded engine,
/// so the roadmap (and every answer) is reproducible.
class CellSampler : public ob::ValidStateSampler {
 public:
  CellSampler(const ob::SpaceInformation* si, const IslandGrid* grid, const std::vector<int32_t>* cells, int cols,
              uint64_t seed)
      : ob::ValidStateSampler(si), grid_(grid), cells_(cells), cols_(cols), rng_(seed) {
    name_ = "navbench_cells";
  }
  bool sample(ob::State* state) override {
    const int32_t ci = (*cells_)[uniformIndex(rng_, cells_->size())];
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    v[0] = ci % cols_ + uniform01(rng_);
    v[1] = ci / cols_ + uniform01(rng_);
    return true;
  }
  bool sampleNear(ob::State* state, const ob::State* near, double distance) override {
    const double* n = values(near);
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int attempt = 0; attempt < 100; ++attempt) {
      v[0] = n[0] + (2 * uniform01(rng_) - 1) * distance;
      v[1] = n[1] + (2 * uniform01(rng_) - 1) * distance;
      if (grid_->pointFree(Vec2(v[0], v[1]))) return true;
    }
    return false;
  }

 private:
  const IslandGrid* grid_;
  const std::vector<int32_t>* cells_;
  int cols_;
  std::mt19937_64 rng_;
};

/// PRM* that also accepts chosen milestones: the obstacle corners, so every
/// narrow passage between obstacles is in the roadmap (uniform samples alone
/// miss gaps a few cells wide and then pick a longer way round).
class CornerPRMstar : public og::PRMstar {
 public:
  using og::PRMstar::PRMstar;
  void addCorner(const ob::State* s) { addMilestone(si_->cloneState(s)); }
};

void quietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

/// One island: its exact grid geometry and a frozen roadmap (CSR graph in
/// grid units) plus a bucket index over the milestones.
struct IslandRoadmap {
  explicit IslandRoadmap(const NavigableSpace& space, int island) : grid(space, island) {}
  IslandGrid grid;
  std::vector<Vec2> nodes;
  std::vector<uint32_t> offsets{0};
  std::vector<uint32_t> targets;
  std::vector<float> weights;
  std::vector<int32_t> component;
  double bucket = 8.0;  // grid units per bucket
  int b_c0 = 0, b_r0 = 0, b_cols = 0, b_rows = 0;
  std::vector<std::vector<uint32_t>> buckets;

  void index() {
    b_c0 = grid.minCol();
    b_r0 = grid.minRow();
    b_cols = static_cast<int>((grid.maxCol() - b_c0 + 1) / bucket) + 1;
    b_rows = static_cast<int>((grid.maxRow() - b_r0 + 1) / bucket) + 1;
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
  size_t bucketOf(const Vec2& p) const {
    const int bc = std::clamp(static_cast<int>((p.x() - b_c0) / bucket), 0, b_cols - 1);
    const int br = std::clamp(static_cast<int>((p.y() - b_r0) / bucket), 0, b_rows - 1);
    return static_cast<size_t>(br) * b_cols + bc;
  }

  /// Milestones visible from p among the k nearest (grid units), with distances.
  void attach(const Vec2& p, int k, std::vector<std::pair<uint32_t, double>>& out) const {
    out.clear();
    if (nodes.empty()) return;
    const int bc = std::clamp(static_cast<int>((p.x() - b_c0) / bucket), 0, b_cols - 1);
    const int br = std::clamp(static_cast<int>((p.y() - b_r0) / bucket), 0, b_rows - 1);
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
      if (grid.lineOfSight(p, nodes[i])) out.push_back({i, d});
  }
};

}  // namespace

struct Geodesic::Impl {
  std::vector<std::unique_ptr<IslandRoadmap>> islands;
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
  const int cols = s.cols();
  for (const Island& island : s.islands()) {
    auto rm = std::make_unique<IslandRoadmap>(s, island.id);
    const IslandGrid* grid = &rm->grid;
    // Island cells, for the sampler.
    std::vector<int32_t> cells;
    cells.reserve(island.cell_count);
    const Level& level = s.levels()[island.level];
    for (int r = grid->minRow(); r <= grid->maxRow(); ++r)
      for (int c = grid->minCol(); c <= grid->maxCol(); ++c)
        if (level.island[static_cast<size_t>(r) * cols + c] == island.id) cells.push_back(r * cols + c);
    const double want = std::clamp<double>(config_.roadmap_density * island.area, config_.min_roadmap_vertices,
                                           config_.max_roadmap_vertices);
    const unsigned target =
        static_cast<unsigned>(std::min<double>(want, cells.size())) + static_cast<unsigned>(grid->corners().size());
    // Tiny islands (a few cells) are answered by line of sight / grid search.
    if (target >= 2 && island.cell_count >= 4) {
      auto state_space = std::make_shared<ob::RealVectorStateSpace>(2);
      ob::RealVectorBounds bounds(2);
      bounds.setLow(0, grid->minCol());
      bounds.setHigh(0, grid->maxCol() + 1);
      bounds.setLow(1, grid->minRow());
      bounds.setHigh(1, grid->maxRow() + 1);
      state_space->setBounds(bounds);
      auto si = std::make_shared<ob::SpaceInformation>(state_space);
      si->setStateValidityChecker([grid](const ob::State* st) {
        const double* v = values(st);
        return grid->pointFree(Vec2(v[0], v[1]));
      });
      si->setMotionValidator(std::make_shared<LineOfSightValidator>(si, grid));
      const uint64_t seed = config_.seed ^ (0x9E3779B97F4A7C15ull * (static_cast<uint64_t>(island.id) + 1));
      si->setValidStateSamplerAllocator([grid, &cells, cols, seed](const ob::SpaceInformation* info) {
        return std::make_shared<CellSampler>(info, grid, &cells, cols, seed);
      });
      si->setup();
      CornerPRMstar prm(si);
      prm.setProblemDefinition(std::make_shared<ob::ProblemDefinition>(si));
      prm.setup();
      {
        // Corner milestones sit a hair inside a free cell next to the corner
        // (the taut-path step snaps to the exact corner later), with a tiny
        // seeded jitter: no two milestone distances tie, so OMPL's nearest
        // neighbours (GNAT) give the same roadmap on every run.
        std::mt19937_64 jitter(seed ^ 0xC0FFEEull);
        ob::State* st = si->allocState();
        for (const detail::Corner& k : grid->corners()) {
          double* v = st->as<ob::RealVectorStateSpace::StateType>()->values;
          Vec2 dir(-k.sx, -k.sz);
          if (k.sx == 0 && k.sz == 0)  // pinch: the free pair is (-,-)/(+,+) or (+,-)/(-,+)
            dir = grid->free(static_cast<int>(k.p.x()), static_cast<int>(k.p.y())) ? Vec2(1, 1) : Vec2(1, -1);
          v[0] = k.p.x() + 1e-3 * dir.x() + (uniform01(jitter) - 0.5) * 1e-4;
          v[1] = k.p.y() + 1e-3 * dir.y() + (uniform01(jitter) - 0.5) * 1e-4;
          if (grid->pointFree(Vec2(v[0], v[1]))) prm.addCorner(st);
        }
        si->freeState(st);
      }
      // A milestone count, not a time budget: the roadmap is the same on every machine.
      prm.growRoadmap(ob::PlannerTerminationCondition([&] { return prm.milestoneCount() >= target; }));
      ob::PlannerData data(si);
      prm.getPlannerData(data);
      const unsigned n = data.numVertices();
      rm->nodes.resize(n);
      for (unsigned i = 0; i < n; ++i) {
        const double* v = values(data.getVertex(i).getState());
        rm->nodes[i] = Vec2(v[0], v[1]);
      }
      std::vector<unsigned> out;
      for (unsigned i = 0; i < n; ++i) {
        data.getEdges(i, out);
        std::sort(out.begin(), out.end());
        for (unsigned j : out) {
          rm->targets.push_back(j);
          rm->weights.push_back(static_cast<float>((rm->nodes[i] - rm->nodes[j]).norm()));
        }
        rm->offsets.push_back(static_cast<uint32_t>(rm->targets.size()));
      }
      // PlannerData edges may be one-directional: symmetrise.
      std::vector<std::vector<std::pair<uint32_t, float>>> adj(n);
      for (unsigned i = 0; i < n; ++i)
        for (uint32_t k = rm->offsets[i]; k < rm->offsets[i + 1]; ++k) {
          adj[i].push_back({rm->targets[k], rm->weights[k]});
          adj[rm->targets[k]].push_back({i, rm->weights[k]});
        }
      rm->offsets.assign(1, 0);
      rm->targets.clear();
      rm->weights.clear();
      for (auto& a : adj) {
        std::sort(a.begin(), a.end());
        a.erase(std::unique(a.begin(), a.end(), [](const auto& x, const auto& y) { return x.first == y.first; }),
                a.end());
        for (const auto& [j, w] : a) {
          rm->targets.push_back(j);
          rm->weights.push_back(w);
        }
        rm->offsets.push_back(static_cast<uint32_t>(rm->targets.size()));
      }
    }
    rm->index();
    impl_->islands.push_back(std::move(rm));
  }
  prepare_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Geodesic::~Geodesic() = default;

size_t Geodesic::roadmapVertices() const {
  size_t n = 0;
  for (const auto& i : impl_->islands) n += i->nodes.size();
  return n;
}

size_t Geodesic::roadmapEdges() const {
  size_t n = 0;
  for (const auto& i : impl_->islands) n += i->targets.size();
  return n;
}

float Geodesic::distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const {
  return path(from, to).distance;
}

GeodesicPath Geodesic::path(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const {
  const detail::Endpoints e = detail::resolveEndpoints(*space_, from, to, config_.max_snap_distance);
  if (!e.ok) return {};
  const IslandRoadmap& rm = *impl_->islands[e.island];
  const IslandGrid& grid = rm.grid;
  const Vec2 a = grid.toGrid(e.from_snap), b = grid.toGrid(e.to_snap);
  if (grid.lineOfSight(a, b)) return detail::makePath(grid, e, {a, b});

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
  // No roadmap route (tiny island, unconnected roadmap parts): search the cells.
  if (route.empty()) route = grid.gridSearch(a, b);
  if (route.empty()) return {};
  return detail::makePath(grid, e, grid.tighten(std::move(route)));
}

}  // namespace navbench::episodes
