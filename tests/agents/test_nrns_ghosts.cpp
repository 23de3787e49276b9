// NRNS's ghost validity on hand-built depth images (an open room, a wall
// ahead, a corridor), checked against walking distances computed another
// way: exact shortest paths around the obstacles the images show, grown by
// the body's radius, on a visibility graph of their corners.
#include "agents/nrns/Ghosts.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

using namespace navbench;

namespace {

constexpr int kW = 640, kH = 480;
const double kF = 0.5 * kW / std::tan(M_PI / 3);  // HFOV 120

/// A depth image from a function of the ray (right, up per unit forward):
/// the forward distance to the first surface, 0 for none.
cv::Mat depthOf(const std::function<double(double, double)>& forwardDistance) {
  cv::Mat d(kH, kW, CV_32F);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) d.at<float>(v, u) = static_cast<float>(forwardDistance((u + 0.5 - 0.5 * kW) / kF, (0.5 * kH - v - 0.5) / kF));
  return d;
}

/// An obstacle seen from above, in (right, forward) meters.
struct Box {
  double x0, z0, x1, z1;
};

/// Whether segment a-b passes through the inside of `b` (touching is fine).
bool crosses(double ax, double az, double bx, double bz, const Box& r) {
  const double e = 1e-6;
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dz = bz - az;
  const double p[4] = {-dx, dx, -dz, dz};
  const double q[4] = {ax - (r.x0 + e), (r.x1 - e) - ax, az - (r.z0 + e), (r.z1 - e) - az};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
    }
  }
  return t0 < t1;
}

/// The exact shortest walk from the origin to (x, z) around `boxes`.
double shortestWalk(double x, double z, const std::vector<Box>& boxes) {
  std::vector<std::pair<double, double>> nodes = {{0, 0}, {x, z}};
  for (const Box& b : boxes)
    for (double cx : {b.x0, b.x1})
      for (double cz : {b.z0, b.z1}) nodes.push_back({cx, cz});
  const size_t n = nodes.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<bool> done(n, false);
  dist[0] = 0;
  for (size_t it = 0; it < n; ++it) {
    size_t u = n;
    for (size_t i = 0; i < n; ++i)
      if (!done[i] && (u == n || dist[i] < dist[u])) u = i;
    if (u == n || !std::isfinite(dist[u])) break;
    done[u] = true;
    for (size_t v = 0; v < n; ++v) {
      bool free = true;
      for (const Box& b : boxes) free = free && !crosses(nodes[u].first, nodes[u].second, nodes[v].first, nodes[v].second, b);
      if (free) dist[v] = std::min(dist[v], dist[u] + std::hypot(nodes[u].first - nodes[v].first, nodes[u].second - nodes[v].second));
    }
  }
  return dist[1];
}

/// Checks every ghost against the exact walks: valid iff the 6 m point's
/// walk is under 1.05 times the straight line or the 2 m point's under 1.025
/// times. Directions within `margin` of a threshold are not judged (the
/// grid's 5 cm cells move a ratio by about that much). Returns how many
/// ghosts were judged valid and invalid.
std::pair<int, int> expectGhostsMatch(const cv::Mat& depth, const std::vector<Box>& grown, double margin = 0.03) {
  nrns::EgoMapConfig c;
  const cv::Mat map = nrns::egocentricMap(depth, c);
  nrns::GhostConfig g;
  int valid = 0, invalid = 0;
  for (const nrns::Ghost& ghost : nrns::ghostsOf(map, c.cell_m, g)) {
    if (ghost.angle_rad == static_cast<float>(M_PI)) {
      EXPECT_TRUE(ghost.valid);  // the turn-around
      continue;
    }
    const double a = std::clamp<double>(ghost.angle_rad, -55 * M_PI / 180, 55 * M_PI / 180);
    const auto ratio = [&](double r) { return shortestWalk(-std::sin(a) * r, std::cos(a) * r, grown) / r; };
    const double far = ratio(6.0), near = ratio(2.0);
    const bool farClear = std::abs(far - 1.05) > margin, nearClear = std::abs(near - 1.025) > margin;
    const bool expected = far < 1.05 || near < 1.025;
    // Judged only when the clear side decides it.
    if ((far < 1.05 && farClear) || (near < 1.025 && nearClear) || (farClear && nearClear)) {
      EXPECT_EQ(ghost.valid, expected) << "ghost at " << ghost.angle_rad * 180 / M_PI << " deg: exact walk ratios "
                                       << far << " (6 m), " << near << " (2 m); grid " << ghost.far_ratio << ", "
                                       << ghost.near_ratio;
      (expected ? valid : invalid)++;
    }
  }
  return {valid, invalid};
}

}  // namespace

TEST(NrnsGhosts, AnOpenRoomLeavesEveryGhostValid) {
  // A wall 9 m ahead, beyond both check points.
  const cv::Mat depth = depthOf([](double, double) { return 9.0; });
  const auto [valid, invalid] = expectGhostsMatch(depth, {{-15.6, 8.9, 15.6, 9.1}});
  EXPECT_EQ(valid, 9);
  EXPECT_EQ(invalid, 0);
}

TEST(NrnsGhosts, AWallAheadBlocksTheForwardGhosts) {
  // A wall across the view 1.2 m ahead: a constant depth. Its ends show at
  // +-1.2 tan(60) = 2.08 m; it is grown by the body's 0.1 m.
  const cv::Mat depth = depthOf([](double, double) { return 1.2; });
  const nrns::EgoMapConfig c;
  const cv::Mat map = nrns::egocentricMap(depth, c);
  // The wall band is in the map 1.2 m ahead of the agent, and nothing else is.
  EXPECT_EQ(map.at<uint8_t>(c.size / 2 - 24, c.size / 2), nrns::kObstacle);
  EXPECT_EQ(map.at<uint8_t>(c.size / 2 - 10, c.size / 2), nrns::kUnseen);
  const auto [valid, invalid] = expectGhostsMatch(depth, {{-2.18, 1.1, 2.18, 1.3}});
  EXPECT_GE(invalid, 5);  // 0, +-15, +-30 at least
  const std::vector<nrns::Ghost> ghosts = nrns::ghostsOf(map, c.cell_m, {});
  EXPECT_FALSE(ghosts[0].valid);  // straight ahead
  EXPECT_GT(valid + invalid, 6);
}

TEST(NrnsGhosts, ACorridorKeepsTheStraightGhost) {
  // Walls 0.6 m left and right, parallel to the heading: a ray of slope s
  // sideways meets one at forward distance 0.6 / |s| (beyond 10 m: unseen).
  const cv::Mat depth = depthOf([](double right, double) {
    const double z = 0.6 / std::max(std::abs(right), 1e-9);
    return z <= 10.0 ? z : 0.0;
  });
  // Seen from z = 0.6 / tan(60) = 0.35 m to 10 m; grown by 0.1 m.
  const double z0 = 0.6 / std::tan(M_PI / 3) - 0.1;
  const auto [valid, invalid] = expectGhostsMatch(depth, {{0.5, z0, 0.7, 10.1}, {-0.7, z0, -0.5, 10.1}});
  EXPECT_EQ(invalid, 0);
  const nrns::EgoMapConfig c;
  const std::vector<nrns::Ghost> ghosts = nrns::ghostsOf(nrns::egocentricMap(depth, c), c.cell_m, {});
  EXPECT_TRUE(ghosts[0].valid);
  EXPECT_NEAR(ghosts[0].far_ratio, 1.0, 0.01);  // straight down the corridor
  // The side ghosts' 6 m points lie outside the corridor, reached around the
  // walls' near ends: beside the agent, outside the 120-degree view, nothing
  // is seen. So they are valid too (a single view's limit), and every judged
  // ghost agrees with the exact walks.
  EXPECT_GE(valid + invalid, 5);
}

TEST(NrnsGhosts, BadImagesAreNamedErrors) {
  EXPECT_THROW(nrns::egocentricMap(cv::Mat(4, 4, CV_8U), {}), Error);
  EXPECT_THROW(nrns::ghostsOf(cv::Mat(4, 5, CV_8U), 0.05f, {}), Error);
}
