#include "nav/RegionGeometry.h"

#include "nav/PathPolyline.h"
#include "nav/Tighten.h"
#include "core/Error.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace navbench::nav::detail {

namespace {

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

int side(double v, double tol) { return v > tol ? 1 : (v < -tol ? -1 : 0); }

}  // namespace

RegionGeometry::RegionGeometry(const FreeRegion& region) : region_(&region) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  min_ = Vec2(kInf, kInf);
  max_ = Vec2(-kInf, -kInf);
  for (const Ring& ring : region.rings) {
    area_ += ringArea(ring);
    const size_t n = ring.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2& u = ring[(i + n - 1) % n];
      const Vec2& v = ring[i];
      const Vec2& w = ring[(i + 1) % n];
      min_ = min_.cwiseMin(v);
      max_ = max_.cwiseMax(v);
      edges_.push_back({v, w});
      // Free space is on the left of every edge: a right turn is reflex.
      if (cross2(v - u, w - v) < -1e-14) {
        const Vec2 d1 = (v - u).normalized(), d2 = (w - v).normalized();
        const Vec2 n1(-d1.y(), d1.x()), n2(-d2.y(), d2.x());
        Vec2 in = n1 + n2;
        in = in.norm() > 1e-12 ? in.normalized() : n1;
        corners_.push_back({v, u, w, in});
      }
    }
  }
  if (edges_.empty()) {
    min_ = max_ = Vec2::Zero();
    return;
  }
  cols_ = std::max(1, static_cast<int>(std::ceil((max_.x() - min_.x()) / cell_)));
  rows_ = std::max(1, static_cast<int>(std::ceil((max_.y() - min_.y()) / cell_)));
  edge_buckets_.assign(static_cast<size_t>(cols_) * rows_, {});
  corner_buckets_.assign(edge_buckets_.size(), {});
  for (size_t k = 0; k < edges_.size(); ++k) {
    const Edge& e = edges_[k];
    const int c0 = col(std::min(e.a.x(), e.b.x()) - kEps), c1 = col(std::max(e.a.x(), e.b.x()) + kEps);
    const int r0 = row(std::min(e.a.y(), e.b.y()) - kEps), r1 = row(std::max(e.a.y(), e.b.y()) + kEps);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) edge_buckets_[static_cast<size_t>(r) * cols_ + c].push_back(static_cast<int>(k));
  }
  for (size_t k = 0; k < corners_.size(); ++k)
    corner_buckets_[static_cast<size_t>(row(corners_[k].p.y())) * cols_ + col(corners_[k].p.x())].push_back(
        static_cast<int>(k));
}

int RegionGeometry::col(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - min_.x()) / cell_)), 0, cols_ - 1);
}
int RegionGeometry::row(double z) const {
  return std::clamp(static_cast<int>(std::floor((z - min_.y()) / cell_)), 0, rows_ - 1);
}

bool RegionGeometry::pointFree(const Vec2& p) const {
  if (edges_.empty() || p.x() < min_.x() - kEps || p.y() < min_.y() - kEps || p.x() > max_.x() + kEps ||
      p.y() > max_.y() + kEps)
    return false;
  const int c0 = col(p.x()), r = row(p.y());
  for (int k : bucket(c0, r))
    if (segmentDistance(p, edges_[k].a, edges_[k].b) <= kEps) return true;
  // Crossings of the ray towards +x; an edge spanning several buckets of the
  // row counts only in the bucket holding its crossing.
  bool inside = false;
  for (int c = c0; c < cols_; ++c) {
    for (int k : bucket(c, r)) {
      const Vec2& a = edges_[k].a;
      const Vec2& b = edges_[k].b;
      if ((a.y() > p.y()) == (b.y() > p.y())) continue;
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x > p.x() && col(x) == c) inside = !inside;
    }
  }
  return inside;
}

bool RegionGeometry::lineOfSight(const Vec2& a, const Vec2& b) const {
  if (!pointFree(a) || !pointFree(b)) return false;
  const Vec2 d = b - a;
  const double len = d.norm();
  if (len <= kEps) return true;
  // Parameters where the segment touches the boundary; a proper crossing
  // fails at once, and pieces between touches are decided by their midpoint.
  std::vector<double> ts{0.0, 1.0};
  auto addT = [&](double t) {
    if (t > 0.0 && t < 1.0) ts.push_back(t);
  };
  // Walk the buckets the segment passes (Amanatides-Woo). Edges sit in every
  // bucket their box (grown by kEps) overlaps, so a segment through a bucket
  // corner meets every edge it can touch there.
  int c = col(a.x()), r = row(a.y());
  const int c_end = col(b.x()), r_end = row(b.y());
  const int sc = d.x() > 0 ? 1 : -1, sr = d.y() > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto boundary = [&](int i, double o, double s, int step) { return o + (i + (step > 0 ? 1 : 0)) * s; };
  double t_max_c = d.x() != 0 ? (boundary(c, min_.x(), cell_, sc) - a.x()) / d.x() : kInf;
  double t_max_r = d.y() != 0 ? (boundary(r, min_.y(), cell_, sr) - a.y()) / d.y() : kInf;
  const double t_dc = d.x() != 0 ? cell_ / std::fabs(d.x()) : kInf;
  const double t_dr = d.y() != 0 ? cell_ / std::fabs(d.y()) : kInf;
  const double tol = kEps * len;
  for (int guard = 0; guard < cols_ + rows_ + 4; ++guard) {
    for (int k : bucket(c, r)) {
      const Vec2& p = edges_[k].a;
      const Vec2& q = edges_[k].b;
      const Vec2 e = q - p;
      const double el = e.norm();
      const int s1 = side(cross2(d, p - a), tol), s2 = side(cross2(d, q - a), tol);
      const int s3 = side(cross2(e, a - p), kEps * el), s4 = side(cross2(e, b - p), kEps * el);
      if (s1 * s2 < 0 && s3 * s4 < 0) return false;
      // A vertex on the segment splits it; the pieces are decided below.
      if (s1 == 0) addT((p - a).dot(d) / (len * len));
      if (s2 == 0) addT((q - a).dot(d) / (len * len));
    }
    if (c == c_end && r == r_end) break;
    if (t_max_c < t_max_r) {
      if (t_max_c > 1.0) break;
      c += sc;
      t_max_c += t_dc;
    } else {
      if (t_max_r > 1.0) break;
      r += sr;
      t_max_r += t_dr;
    }
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) break;
  }
  std::sort(ts.begin(), ts.end());
  for (size_t i = 1; i < ts.size(); ++i) {
    if ((ts[i] - ts[i - 1]) * len <= kEps) continue;
    if (!pointFree(a + d * (0.5 * (ts[i - 1] + ts[i])))) return false;
  }
  return true;
}

void RegionGeometry::cornersInTriangle(const Vec2& a, const Vec2& b, const Vec2& c, std::vector<int>& out) const {
  out.clear();
  if (corners_.empty()) return;
  const double lo_x = std::min({a.x(), b.x(), c.x()}), hi_x = std::max({a.x(), b.x(), c.x()});
  const double lo_z = std::min({a.y(), b.y(), c.y()}), hi_z = std::max({a.y(), b.y(), c.y()});
  const double area = cross2(b - a, c - a);
  if (std::fabs(area) < 1e-18) return;
  const double sign = area > 0 ? 1.0 : -1.0;
  const double tol = 1e-12;
  for (int r = row(lo_z - kEps); r <= row(hi_z + kEps); ++r) {
    for (int cc = col(lo_x - kEps); cc <= col(hi_x + kEps); ++cc) {
      for (int k : corner_buckets_[static_cast<size_t>(r) * cols_ + cc]) {
        const Vec2& p = corners_[k].p;
        if (p.x() < lo_x - kEps || p.x() > hi_x + kEps || p.y() < lo_z - kEps || p.y() > hi_z + kEps) continue;
        if (sign * cross2(b - a, p - a) < -tol || sign * cross2(c - b, p - b) < -tol ||
            sign * cross2(a - c, p - c) < -tol)
          continue;
        out.push_back(k);
      }
    }
  }
}

bool RegionGeometry::tangent(int k, const Vec2& q) const {
  const RegionCorner& c = corners_[static_cast<size_t>(k)];
  const Vec2 d = c.p - q;
  const double s1 = cross2(d, c.prev - q), s2 = cross2(d, c.next - q);
  const double tol = 1e-12 * (d.norm() + 1.0);
  return !((s1 > tol && s2 < -tol) || (s1 < -tol && s2 > tol));
}

std::vector<Vec2> RegionGeometry::tighten(std::vector<Vec2> path) const {
  return detail::tighten(*this, std::move(path), kEps);
}

}  // namespace navbench::nav::detail

namespace navbench::nav::detail {

namespace {

/// Resolves one point; false when it is off the map.
bool resolvePoint(const NavigableSpace& space, const std::vector<RegionGeometry>& regions, const Eigen::Vector3f& p,
                  float max_snap, Eigen::Vector3f& out, int& region) {
  const int island = space.islandOf(p);
  if (island >= 0) {
    region = space.regionOfIsland(island);
    out = Eigen::Vector3f(p.x(), space.floorHeight(p), p.z());
    return true;
  }
  const std::optional<Eigen::Vector3f> q = space.snap(p, max_snap);
  if (!q) return false;
  region = space.regionOfIsland(space.islandOf(*q));
  // Inside the free region though on no conservative cell (by a wall, in a
  // narrow door): the point itself, no leg.
  const bool same_floor = std::fabs(p.y() - q->y()) <= space.config().vertical_tolerance;
  out = same_floor && regions[region].pointFree(Vec2(p.x(), p.z())) ? Eigen::Vector3f(p.x(), q->y(), p.z()) : *q;
  return true;
}

}  // namespace

RegionEndpoints resolveRegionEndpoints(const NavigableSpace& space, const std::vector<RegionGeometry>& regions,
                                       const Eigen::Vector3f& from, const Eigen::Vector3f& to, float max_snap) {
  requireFinite(from, "start");
  requireFinite(to, "goal");
  RegionEndpoints e;
  e.from = from;
  e.to = to;
  int ra = -1, rb = -1;
  if (!resolvePoint(space, regions, from, max_snap, e.from_snap, ra) ||
      !resolvePoint(space, regions, to, max_snap, e.to_snap, rb) || ra != rb)
    return e;
  e.region = ra;
  e.ok = true;
  return e;
}

GeodesicPath makeRegionPath(const NavigableSpace& space, const RegionGeometry& region, const RegionEndpoints& e,
                            const std::vector<Vec2>& path) {
  const FreeRegion& r = region.region();
  std::vector<Eigen::Vector3f> bends;
  float last_y = e.from_snap.y();
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    // Corners lie off the cells (by the obstacles): y from the region's
    // floor, or from the cell below when there is one, else the last y.
    float y = r.exact ? r.floor_y : last_y;
    if (!r.exact) {
      const int c = space.colOf(static_cast<float>(path[i].x())), row = space.rowOf(static_cast<float>(path[i].y()));
      if (space.islandAt(r.level, c, row) >= 0) y = space.cellCenter(r.level, c, row).y();
    }
    last_y = y;
    bends.emplace_back(static_cast<float>(path[i].x()), y, static_cast<float>(path[i].y()));
  }
  return assemblePath(e.from, e.from_snap, bends, e.to_snap, e.to);
}

}  // namespace navbench::nav::detail
