#include "nav/GridGeometry.h"

#include "nav/PathPolyline.h"
#include "nav/Tighten.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace navbench::nav::detail {

namespace {

constexpr double kEps = 1e-9;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Cells whose closure contains coordinate x: one, or two when x is on a grid line.
int closureCells(double x, int out[2]) {
  const double f = std::floor(x);
  if (x - f < kEps) {
    out[0] = static_cast<int>(f) - 1;
    out[1] = static_cast<int>(f);
    return 2;
  }
  if (f + 1 - x < kEps) {
    out[0] = static_cast<int>(f);
    out[1] = static_cast<int>(f) + 1;
    return 2;
  }
  out[0] = static_cast<int>(f);
  return 1;
}

}  // namespace

IslandGrid::IslandGrid(const NavigableSpace& space, int island)
    : space_(&space), island_(island), level_(space.islands().at(island).level), cols_(space.cols()),
      rows_(space.rows()), cells_(space.levels()[level_].island.data()) {
  min_c_ = cols_;
  min_r_ = rows_;
  max_c_ = -1;
  max_r_ = -1;
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c)
      if (free(c, r)) {
        min_c_ = std::min(min_c_, c);
        max_c_ = std::max(max_c_, c);
        min_r_ = std::min(min_r_, r);
        max_r_ = std::max(max_r_, r);
      }
  // Convex obstacle corners: grid points with exactly one blocked cell among
  // the four around them, or two diagonal ones (a pinch).
  for (int j = min_r_; j <= max_r_ + 1; ++j) {
    for (int i = min_c_; i <= max_c_ + 1; ++i) {
      const bool f00 = free(i - 1, j - 1), f10 = free(i, j - 1), f01 = free(i - 1, j), f11 = free(i, j);
      const int n = f00 + f10 + f01 + f11;
      Corner k;
      k.p = Vec2(i, j);
      if (n == 3) {
        k.sx = (!f10 || !f11) ? 1 : -1;
        k.sz = (!f01 || !f11) ? 1 : -1;
        corners_.push_back(k);
      } else if (n == 2 && f00 == f11) {
        corners_.push_back(k);  // pinch: sx = sz = 0
      }
    }
  }
  bcols_ = (max_c_ - min_c_ + 2) / kBucket + 1;
  brows_ = (max_r_ - min_r_ + 2) / kBucket + 1;
  buckets_.resize(static_cast<size_t>(bcols_) * brows_);
  for (size_t k = 0; k < corners_.size(); ++k) {
    const int bc = (static_cast<int>(corners_[k].p.x()) - min_c_) / kBucket;
    const int br = (static_cast<int>(corners_[k].p.y()) - min_r_) / kBucket;
    buckets_[static_cast<size_t>(br) * bcols_ + bc].push_back(static_cast<int>(k));
  }
}

bool IslandGrid::pointFree(const Vec2& p) const {
  int cs[2], rs[2];
  const int nc = closureCells(p.x(), cs), nr = closureCells(p.y(), rs);
  for (int a = 0; a < nc; ++a)
    for (int b = 0; b < nr; ++b)
      if (free(cs[a], rs[b])) return true;
  return false;
}

bool IslandGrid::lineOfSight(const Vec2& a, const Vec2& b) const {
  const Vec2 d = b - a;
  if (std::fabs(d.x()) < kEps && std::fabs(d.y()) < kEps) return pointFree(a);
  // Parameters t in [0, 1] where the segment crosses grid lines; between two
  // consecutive crossings the open piece lies in one cell (or on one cell
  // edge), so testing its midpoint against the closure decides the piece.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double tu = kInf, su = kInf, tv = kInf, sv = kInf;
  if (d.x() > 0) {
    tu = (std::floor(a.x()) + 1 - a.x()) / d.x();
    su = 1.0 / d.x();
  } else if (d.x() < 0) {
    tu = (std::ceil(a.x()) - 1 - a.x()) / d.x();
    su = -1.0 / d.x();
  }
  if (d.y() > 0) {
    tv = (std::floor(a.y()) + 1 - a.y()) / d.y();
    sv = 1.0 / d.y();
  } else if (d.y() < 0) {
    tv = (std::ceil(a.y()) - 1 - a.y()) / d.y();
    sv = -1.0 / d.y();
  }
  double t0 = 0.0;
  const double len = d.norm();
  const double min_piece = 1e-9 / std::max(len, 1.0);
  while (true) {
    const double t1 = std::min({tu, tv, 1.0});
    if (t1 - t0 > min_piece) {
      const Vec2 m = a + d * (0.5 * (t0 + t1));
      if (!pointFree(m)) return false;
    }
    if (t1 >= 1.0) break;
    if (tu <= t1) tu += su;
    if (tv <= t1) tv += sv;
    t0 = t1;
  }
  return true;
}

void IslandGrid::cornersInTriangle(const Vec2& a, const Vec2& b, const Vec2& c, std::vector<int>& out) const {
  out.clear();
  const double lo_u = std::min({a.x(), b.x(), c.x()}), hi_u = std::max({a.x(), b.x(), c.x()});
  const double lo_v = std::min({a.y(), b.y(), c.y()}), hi_v = std::max({a.y(), b.y(), c.y()});
  const int bc0 = std::clamp(static_cast<int>(std::floor((lo_u - 1 - min_c_) / kBucket)), 0, bcols_ - 1);
  const int bc1 = std::clamp(static_cast<int>(std::floor((hi_u + 1 - min_c_) / kBucket)), 0, bcols_ - 1);
  const int br0 = std::clamp(static_cast<int>(std::floor((lo_v - 1 - min_r_) / kBucket)), 0, brows_ - 1);
  const int br1 = std::clamp(static_cast<int>(std::floor((hi_v + 1 - min_r_) / kBucket)), 0, brows_ - 1);
  const double area = cross(b - a, c - a);
  if (std::fabs(area) < 1e-12) return;
  const double sign = area > 0 ? 1.0 : -1.0;
  const double tol = 1e-9;
  for (int br = br0; br <= br1; ++br) {
    for (int bc = bc0; bc <= bc1; ++bc) {
      for (int k : buckets_[static_cast<size_t>(br) * bcols_ + bc]) {
        const Vec2& p = corners_[k].p;
        if (p.x() < lo_u - tol || p.x() > hi_u + tol || p.y() < lo_v - tol || p.y() > hi_v + tol) continue;
        if (sign * cross(b - a, p - a) < -tol || sign * cross(c - b, p - b) < -tol ||
            sign * cross(a - c, p - c) < -tol)
          continue;
        out.push_back(k);
      }
    }
  }
}

std::vector<Vec2> IslandGrid::tighten(std::vector<Vec2> p) const { return detail::tighten(*this, std::move(p), 1e-9); }

std::vector<Vec2> IslandGrid::gridSearch(const Vec2& a, const Vec2& b) const {
  // Start/goal cells: a free cell whose closure holds the point.
  auto cellOf = [&](const Vec2& p, int& c, int& r) {
    int cs[2], rs[2];
    const int nc = closureCells(p.x(), cs), nr = closureCells(p.y(), rs);
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j < nr; ++j)
        if (free(cs[i], rs[j])) {
          c = cs[i];
          r = rs[j];
          return true;
        }
    return false;
  };
  int ac, ar, bc, br;
  if (!cellOf(a, ac, ar) || !cellOf(b, bc, br)) return {};
  const int w = max_c_ - min_c_ + 1, h = max_r_ - min_r_ + 1;
  auto idx = [&](int c, int r) { return static_cast<size_t>(r - min_r_) * w + (c - min_c_); };
  std::vector<float> cost(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
  std::vector<int32_t> parent(cost.size(), -1);
  using Item = std::pair<float, int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto heuristic = [&](int c, int r) {
    const float dx = std::abs(c - bc), dy = std::abs(r - br);
    return std::max(dx, dy) + (std::sqrt(2.0f) - 1.0f) * std::min(dx, dy);
  };
  cost[idx(ac, ar)] = 0;
  open.push({heuristic(ac, ar), static_cast<int32_t>(idx(ac, ar))});
  const size_t goal = idx(bc, br);
  bool found = false;
  while (!open.empty()) {
    const auto [f, cur] = open.top();
    open.pop();
    const int c = cur % w + min_c_, r = cur / w + min_r_;
    if (f > cost[cur] + heuristic(c, r) + 1e-4f) continue;
    if (static_cast<size_t>(cur) == goal) {
      found = true;
      break;
    }
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (!dr && !dc) continue;
        const int nc = c + dc, nr = r + dr;
        if (!free(nc, nr)) continue;
        const float step = (dr && dc) ? std::sqrt(2.0f) : 1.0f;
        const size_t ni = idx(nc, nr);
        if (cost[cur] + step < cost[ni]) {
          cost[ni] = cost[cur] + step;
          parent[ni] = cur;
          open.push({cost[ni] + heuristic(nc, nr), static_cast<int32_t>(ni)});
        }
      }
    }
  }
  if (!found) return {};
  std::vector<Vec2> rev{b};
  for (int32_t k = static_cast<int32_t>(goal); k >= 0; k = parent[k])
    rev.emplace_back(k % w + min_c_ + 0.5, k / w + min_r_ + 0.5);
  rev.push_back(a);
  std::reverse(rev.begin(), rev.end());
  return rev;
}

Vec2 IslandGrid::toGrid(const Eigen::Vector3f& p) const {
  const double res = space_->resolution();
  return Vec2((p.x() - static_cast<double>(space_->originX())) / res,
              (p.z() - static_cast<double>(space_->originZ())) / res);
}

Eigen::Vector3f IslandGrid::toWorld(const Vec2& g) const {
  const double res = space_->resolution();
  const Level& level = space_->levels()[level_];
  int cs[2], rs[2];
  const int nc = closureCells(g.x(), cs), nr = closureCells(g.y(), rs);
  float y = level.height;
  for (int a = 0; a < nc; ++a)
    for (int b = 0; b < nr; ++b)
      if (free(cs[a], rs[b])) {
        y = level.floor[static_cast<size_t>(rs[b]) * cols_ + cs[a]];
        a = nc;
        break;
      }
  return Eigen::Vector3f(static_cast<float>(space_->originX() + g.x() * res), y,
                         static_cast<float>(space_->originZ() + g.y() * res));
}

Endpoints resolveEndpoints(const NavigableSpace& space, const Eigen::Vector3f& from, const Eigen::Vector3f& to,
                           float max_snap) {
  requireFinite(from, "start");
  requireFinite(to, "goal");
  Endpoints e;
  e.from = from;
  e.to = to;
  auto a = space.snap(from, max_snap);
  auto b = space.snap(to, max_snap);
  if (!a || !b) return e;
  e.from_snap = *a;
  e.to_snap = *b;
  const int ia = space.islandOf(*a), ib = space.islandOf(*b);
  if (ia < 0 || ia != ib) return e;
  e.island = ia;
  e.ok = true;
  return e;
}

GeodesicPath makePath(const IslandGrid& grid, const Endpoints& e, const std::vector<Vec2>& grid_path) {
  std::vector<Eigen::Vector3f> bends;
  for (size_t i = 1; i + 1 < grid_path.size(); ++i) bends.push_back(grid.toWorld(grid_path[i]));
  return assemblePath(e.from, e.from_snap, bends, e.to_snap, e.to);
}

}  // namespace navbench::nav::detail
