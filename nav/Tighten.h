#pragma once
// Pulls a collision-free polyline taut within its homotopy class (internal to
// nav/). Shared by the exact region geometry and the grid reference, which
// differ only in what "line of sight" and "obstacle corner" mean.
//
// Geometry must provide: bool lineOfSight(Vec2, Vec2); void
// cornersInTriangle(Vec2 a, Vec2 b, Vec2 c, std::vector<int>& out) (indices
// of corners in the closed triangle); Vec2 cornerPoint(int).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace navbench::nav::detail {

using Vec2 = Eigen::Vector2d;

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Convex hull (counter-clockwise, no collinear points) of `pts`.
inline std::vector<Vec2> convexHull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& p, const Vec2& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end(), [](const Vec2& p, const Vec2& q) { return (p - q).norm() < 1e-12; }),
            pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 1e-12) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 1e-12) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// The result bends only at obstacle corners and is never longer than the
/// input. `eps` is the length scale below which points coincide.
template <typename Geometry>
std::vector<Vec2> tighten(const Geometry& g, std::vector<Vec2> p, double eps) {
  std::vector<Vec2> q;
  for (const Vec2& x : p)
    if (q.empty() || (x - q.back()).norm() > eps) q.push_back(x);
  if (q.size() <= 2) return q.empty() ? p : q;

  // Greedy shortcut: from each kept point jump to the farthest visible one.
  std::vector<Vec2> s{q.front()};
  for (size_t i = 0; i + 1 < q.size();) {
    size_t j = q.size() - 1;
    while (j > i + 1 && !g.lineOfSight(q[i], q[j])) --j;
    s.push_back(q[j]);
    i = j;
  }
  p.swap(s);

  // Each interior vertex v between a and b is replaced by the convex chain of
  // the obstacle corners inside triangle (a, v, b): the shortest way from a
  // to b that keeps those obstacles on the same side. Every replacement
  // shortens the path, so this ends with every vertex on a corner.
  std::vector<int> inside;
  std::vector<Vec2> pts;
  for (int round = 0; round < 200; ++round) {
    bool changed = false;
    for (size_t i = 1; i + 1 < p.size();) {
      const Vec2 a = p[i - 1], v = p[i], b = p[i + 1];
      if (g.lineOfSight(a, b)) {
        p.erase(p.begin() + static_cast<long>(i));
        changed = true;
        continue;
      }
      g.cornersInTriangle(a, v, b, inside);
      const Vec2 e = b - a;
      Vec2 n(-e.y(), e.x());
      if (n.dot(v - a) < 0) n = -n;
      pts.assign({a, b});
      const double nn = n.norm();
      for (int k : inside) {
        const Vec2 c = g.cornerPoint(k);
        if (n.dot(c - a) / nn > 1e-3 * eps && (c - a).norm() > eps && (c - b).norm() > eps) pts.push_back(c);
      }
      std::vector<Vec2> chain;
      if (pts.size() > 2) {
        const std::vector<Vec2> h = convexHull(pts);
        int ia = -1, ib = -1;
        for (size_t k = 0; k < h.size(); ++k) {
          if ((h[k] - a).norm() < 1e-12) ia = static_cast<int>(k);
          if ((h[k] - b).norm() < 1e-12) ib = static_cast<int>(k);
        }
        if (ia >= 0 && ib >= 0) {
          const int m = static_cast<int>(h.size());
          // Walk both ways from a to b; keep the arc with the interior points.
          std::vector<Vec2> fwd, bwd;
          for (int k = (ia + 1) % m; k != ib; k = (k + 1) % m) fwd.push_back(h[k]);
          for (int k = (ia - 1 + m) % m; k != ib; k = (k - 1 + m) % m) bwd.push_back(h[k]);
          chain = fwd.size() >= bwd.size() ? fwd : bwd;
          if (!fwd.empty() && !bwd.empty()) chain.clear();  // degenerate hull
        }
      }
      if (chain.empty() || (chain.size() == 1 && (chain[0] - v).norm() < 1e-3 * eps)) {
        ++i;
        continue;
      }
      // Guard against rounding: accept only a valid, shorter replacement.
      bool ok = g.lineOfSight(a, chain.front()) && g.lineOfSight(chain.back(), b);
      for (size_t k = 1; ok && k < chain.size(); ++k) ok = g.lineOfSight(chain[k - 1], chain[k]);
      double len = (chain.front() - a).norm() + (b - chain.back()).norm();
      for (size_t k = 1; k < chain.size(); ++k) len += (chain[k] - chain[k - 1]).norm();
      if (!ok || len >= (v - a).norm() + (b - v).norm() - 1e-6 * eps) {
        ++i;
        continue;
      }
      p.erase(p.begin() + static_cast<long>(i));
      p.insert(p.begin() + static_cast<long>(i), chain.begin(), chain.end());
      i += chain.size();
      changed = true;
    }
    if (!changed) break;
  }
  return p;
}

}  // namespace navbench::nav::detail
