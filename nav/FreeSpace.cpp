// Clipper is used only in this file.
#include "nav/FreeSpace.h"

#include "core/Error.h"
#include "nav/NavigableSpace.h"
#include "sim/Scene.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace navbench::nav {

namespace cl = ClipperLib;

namespace {

constexpr double kScale = 1e5;          // Clipper units per meter (10 micrometres)
constexpr int kDiscSides = 32;          // polygon standing in for the agent's disc
constexpr float kFloorBelow = 0.05f;    // meters: floor triangles may lie this far below h
constexpr float kWalkableNormalY = 0.5f;  // |normal.y| of a floor triangle (as the collision world's)
constexpr float kBandMargin = 1e-3f;    // meters: a surface exactly at max_climb is stepped on
constexpr double kCellPinch = 2e-5;     // meters: cell regions grow this much to join corner contacts

cl::IntPoint toClipper(double x, double z) {
  return cl::IntPoint(static_cast<cl::cInt>(std::llround(x * kScale)), static_cast<cl::cInt>(std::llround(z * kScale)));
}

Ring toRing(const cl::Path& path, bool outer) {
  Ring r;
  r.reserve(path.size());
  for (const cl::IntPoint& p : path) r.emplace_back(p.X / kScale, p.Y / kScale);
  if ((ringArea(r) > 0) != outer) std::reverse(r.begin(), r.end());
  return r;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Convex hull, counter-clockwise, no collinear points.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& p, const auto& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// Minkowski sum of a convex piece with the agent's disc (a circumscribed
/// 32-gon: every point of the true disc is covered).
cl::Path grow(const std::vector<Eigen::Vector2d>& piece, double radius) {
  static const std::vector<Eigen::Vector2d> disc = [] {
    std::vector<Eigen::Vector2d> d;
    const double k = 1.0 / std::cos(M_PI / kDiscSides);
    for (int i = 0; i < kDiscSides; ++i) {
      const double a = 2 * M_PI * (i + 0.5) / kDiscSides;
      d.emplace_back(k * std::cos(a), k * std::sin(a));
    }
    return d;
  }();
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(piece.size() * disc.size());
  for (const auto& p : piece)
    for (const auto& d : disc) pts.push_back(p + radius * d);
  cl::Path out;
  for (const auto& p : hull(std::move(pts))) out.push_back(toClipper(p.x(), p.y()));
  return out;
}

/// Regions of the free space at floor height h: floor minus grown obstacles.
std::vector<FreeRegion> sliceRegions(const sim::Scene& scene, const sim::AgentShape& agent, float h, int level) {
  cl::Paths floor, obstacles;
  const float lo = h + agent.max_climb + kBandMargin, hi = h + agent.height;
  for (const sim::Mesh& m : scene.meshes) {
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Eigen::Vector3f& a = m.positions[m.indices[t]];
      const Eigen::Vector3f& b = m.positions[m.indices[t + 1]];
      const Eigen::Vector3f& c = m.positions[m.indices[t + 2]];
      const std::vector<Eigen::Vector2d> body = sliceTriangle(a, b, c, lo, hi);
      if (!body.empty()) obstacles.push_back(grow(body, agent.radius));
      const Eigen::Vector3f n = (b - a).cross(c - a);
      const float len = n.norm();
      if (len <= 0.0f || std::fabs(n.y()) < kWalkableNormalY * len) continue;
      const std::vector<Eigen::Vector2d> ground = sliceTriangle(a, b, c, h - kFloorBelow, h + agent.max_climb);
      if (ground.size() < 3) continue;
      cl::Path p;
      for (const auto& q : ground) p.push_back(toClipper(q.x(), q.y()));
      // Faces up or down, every piece counter-clockwise: overlapping pieces
      // of opposite winding must not cancel under the non-zero rule.
      if (!cl::Orientation(p)) cl::ReversePath(p);
      floor.push_back(std::move(p));
    }
  }
  // Each side is merged on its own first: a single difference over the raw
  // pieces can leave two pieces of one floor unmerged along a shared edge.
  auto merged = [](const cl::Paths& pieces) {
    cl::Clipper c;
    c.AddPaths(pieces, cl::ptSubject, true);
    cl::Paths out;
    c.Execute(cl::ctUnion, out, cl::pftNonZero, cl::pftNonZero);
    return out;
  };
  cl::Clipper clip;
  clip.AddPaths(merged(floor), cl::ptSubject, true);
  clip.AddPaths(merged(obstacles), cl::ptClip, true);
  cl::PolyTree tree;
  clip.Execute(cl::ctDifference, tree, cl::pftNonZero, cl::pftNonZero);
  std::vector<FreeRegion> out;
  for (cl::PolyNode* node = tree.GetFirst(); node; node = node->GetNext()) {
    if (node->IsHole()) continue;
    FreeRegion r;
    r.level = level;
    r.exact = true;
    r.floor_y = h;
    r.rings.push_back(toRing(node->Contour, true));
    for (const cl::PolyNode* hole : node->Childs) r.rings.push_back(toRing(hole->Contour, false));
    out.push_back(std::move(r));
  }
  return out;
}

/// The closure of an island's cells (row runs merged into rectangles).
FreeRegion cellRegion(const NavigableSpace& space, int island) {
  const int cols = space.cols();
  const double res = space.resolution();
  cl::Paths rects;
  const std::vector<int32_t>& cells = space.islandCells(island);  // sorted row-major
  for (size_t i = 0; i < cells.size();) {
    size_t j = i + 1;
    while (j < cells.size() && cells[j] == cells[j - 1] + 1 && cells[j] / cols == cells[i] / cols) ++j;
    const int r = cells[i] / cols, c0 = cells[i] % cols, c1 = cells[j - 1] % cols + 1;
    const double x0 = space.originX() + c0 * res, x1 = space.originX() + c1 * res;
    const double z0 = space.originZ() + r * res, z1 = space.originZ() + (r + 1) * res;
    rects.push_back({toClipper(x0, z0), toClipper(x1, z0), toClipper(x1, z1), toClipper(x0, z1)});
    i = j;
  }
  // Grown by 20 micrometres (square corners kept), so cells that touch only at a
  // corner, which 8-connected islands allow, join through a hair-wide neck.
  cl::ClipperOffset grow(2.0);
  grow.AddPaths(rects, cl::jtMiter, cl::etClosedPolygon);
  cl::PolyTree tree;
  grow.Execute(tree, kCellPinch * kScale);
  FreeRegion best;
  best.level = space.islands()[island].level;
  best.floor_y = std::numeric_limits<float>::quiet_NaN();
  double best_area = -1;
  // One piece for one island; should rounding still split it, the largest.
  for (cl::PolyNode* node = tree.GetFirst(); node; node = node->GetNext()) {
    if (node->IsHole()) continue;
    FreeRegion r = best;
    r.rings.assign(1, toRing(node->Contour, true));
    for (const cl::PolyNode* hole : node->Childs) r.rings.push_back(toRing(hole->Contour, false));
    const double area = ringArea(r.rings[0]);
    if (area > best_area) {
      best_area = area;
      best = std::move(r);
    }
  }
  return best;
}

bool insideRing(const Ring& ring, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const auto& a = ring[i];
    const auto& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

bool insideRegion(const FreeRegion& r, const Eigen::Vector2d& p) {
  if (r.rings.empty() || !insideRing(r.rings[0], p)) return false;
  for (size_t k = 1; k < r.rings.size(); ++k)
    if (insideRing(r.rings[k], p)) return false;
  return true;
}

}  // namespace

double ringArea(const Ring& ring) {
  double a = 0.0;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) a += cross(ring[j], ring[i]);
  return 0.5 * a;
}

std::vector<Eigen::Vector2d> sliceTriangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                           const Eigen::Vector3f& c, float lo, float hi) {
  if (std::max({a.y(), b.y(), c.y()}) < lo || std::min({a.y(), b.y(), c.y()}) > hi) return {};
  // Sutherland-Hodgman against y >= lo, then y <= hi.
  std::vector<Eigen::Vector3d> poly{a.cast<double>(), b.cast<double>(), c.cast<double>()};
  auto clipAgainst = [&](double y0, double sign) {
    std::vector<Eigen::Vector3d> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector3d& p = poly[i];
      const Eigen::Vector3d& q = poly[(i + 1) % poly.size()];
      const double dp = sign * (p.y() - y0), dq = sign * (q.y() - y0);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    poly.swap(out);
  };
  clipAgainst(lo, 1.0);
  if (!poly.empty()) clipAgainst(hi, -1.0);
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : poly) out.emplace_back(p.x(), p.z());
  return out;
}

FreeSpace buildFreeSpace(const sim::Scene* scene, const NavigableSpace& space) {
  FreeSpace fs;
  const auto& islands = space.islands();
  fs.island_region.assign(islands.size(), -1);
  // Flat islands grouped by floor height (mm), so each height is sliced once.
  std::map<long, std::vector<int>> by_height;
  for (const Island& island : islands) {
    if (!scene) continue;
    const Level& level = space.levels()[island.level];
    std::vector<float> ys;
    for (int32_t ci : space.islandCells(island.id)) ys.push_back(level.floor[ci]);
    std::sort(ys.begin(), ys.end());
    if (ys.back() - ys.front() > kFlatTolerance) continue;
    by_height[std::lround(ys[ys.size() / 2] * 1000.0f)].push_back(island.id);
  }
  for (const auto& [mm, ids] : by_height) {
    const int level = islands[ids.front()].level;
    std::vector<FreeRegion> candidates = sliceRegions(*scene, space.config().agent, mm / 1000.0f, level);
    std::vector<int> used(candidates.size(), -1);
    for (int id : ids) {
      const int32_t ci = space.islandCells(id).front();
      const Eigen::Vector3f c = space.cellCenter(level, ci % space.cols(), ci / space.cols());
      for (size_t k = 0; k < candidates.size(); ++k) {
        if (!insideRegion(candidates[k], Eigen::Vector2d(c.x(), c.z()))) continue;
        if (used[k] < 0) {
          used[k] = static_cast<int>(fs.regions.size());
          fs.regions.push_back(candidates[k]);
        }
        fs.island_region[id] = used[k];
        break;
      }
    }
  }
  // Everything else (no scene, not flat, or a slice that missed the island).
  for (const Island& island : islands) {
    if (fs.island_region[island.id] >= 0) continue;
    fs.island_region[island.id] = static_cast<int>(fs.regions.size());
    fs.regions.push_back(cellRegion(space, island.id));
  }
  return fs;
}

}  // namespace navbench::nav
