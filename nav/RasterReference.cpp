#include "nav/RasterReference.h"

#include "core/Error.h"
#include "nav/GridGeometry.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace navbench::nav {

struct RasterReference::Grids {
  Grids(const NavigableSpace& s, int island) : grid(s, island) {}
  detail::IslandGrid grid;
};

RasterReference::RasterReference(const sim::Scene& scene, const sim::AgentShape& agent, float floor_y,
                                 float resolution) {
  if (!(resolution > 0.0f) || !std::isfinite(floor_y)) fail("raster reference: bad resolution {} or floor {}", resolution, floor_y);
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Aabb b = scene.bounds();
  const double ox = b.min.x() - 2 * resolution, oz = b.min.z() - 2 * resolution;
  const int cols = static_cast<int>(std::ceil((b.max.x() - ox) / resolution)) + 3;
  const int rows = static_cast<int>(std::ceil((b.max.z() - oz) / resolution)) + 3;
  if (static_cast<double>(cols) * rows > 2e8) fail("raster reference: {} x {} pixels is too many", cols, rows);
  cv::Mat obstacle(rows, cols, CV_8U, cv::Scalar(0)), floor(rows, cols, CV_8U, cv::Scalar(0));
  // Fixed-point pixel coordinates (8 fractional bits): pixel (c, r) covers
  // x in [ox + c*res, ox + (c+1)*res), so its centre is at c + 0.5.
  constexpr int kShift = 8;
  auto toPixels = [&](const std::vector<Eigen::Vector2d>& poly) {
    std::vector<cv::Point> pts;
    for (const auto& p : poly)
      pts.emplace_back(static_cast<int>(std::lround(((p.x() - ox) / resolution - 0.5) * (1 << kShift))),
                       static_cast<int>(std::lround(((p.y() - oz) / resolution - 0.5) * (1 << kShift))));
    return pts;
  };
  const float lo = floor_y + agent.max_climb + 1e-3f, hi = floor_y + agent.height;
  for (const sim::Mesh& m : scene.meshes) {
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Eigen::Vector3f& p0 = m.positions[m.indices[t]];
      const Eigen::Vector3f& p1 = m.positions[m.indices[t + 1]];
      const Eigen::Vector3f& p2 = m.positions[m.indices[t + 2]];
      const auto body = sliceTriangle(p0, p1, p2, lo, hi);
      if (!body.empty()) {
        const auto pts = toPixels(body);
        if (pts.size() >= 3) cv::fillConvexPoly(obstacle, pts, cv::Scalar(255), cv::LINE_8, kShift);
        // Walls are edge-on from above: their outline marks the pixels.
        std::vector<std::vector<cv::Point>> outline{pts};
        cv::polylines(obstacle, outline, true, cv::Scalar(255), 1, cv::LINE_8, kShift);
      }
      const Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
      if (n.norm() <= 0.0f || std::fabs(n.y()) < 0.5f * n.norm()) continue;
      const auto ground = sliceTriangle(p0, p1, p2, floor_y - 0.05f, floor_y + agent.max_climb);
      if (ground.size() >= 3) cv::fillConvexPoly(floor, toPixels(ground), cv::Scalar(255), cv::LINE_8, kShift);
    }
  }
  cv::Mat clear = 255 - obstacle, dist;
  cv::distanceTransform(clear, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<uint8_t> mask(static_cast<size_t>(cols) * rows, 0);
  // Obstacle pixels are those whose centre the obstacle covers, so the true
  // boundary lies between 0 and 1 pixel beyond the nearest such centre (half
  // a pixel on average): a pixel is free when its distance minus that half
  // pixel reaches the radius. A gap of exactly 2r then closes and one of
  // 2r + 1 px opens, as in the exact free space.
  const float need = agent.radius / resolution + 0.5f;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      mask[static_cast<size_t>(r) * cols + c] = floor.at<uint8_t>(r, c) && dist.at<float>(r, c) >= need;
  space_ = NavigableSpace::fromMask(mask, cols, rows, static_cast<float>(ox), static_cast<float>(oz), resolution,
                                    floor_y, agent, /*with_free_space=*/false);
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RasterReference::~RasterReference() = default;

float RasterReference::distance(const Eigen::Vector3f& from, const Eigen::Vector3f& to,
                                const std::vector<Eigen::Vector3f>& hint) const {
  const detail::Endpoints e =
      detail::resolveEndpoints(*space_, from, to, 5.0f * space_->resolution());
  if (!e.ok) return std::numeric_limits<float>::infinity();
  const detail::IslandGrid* grid = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = grids_[e.island];
    if (!slot) slot = std::make_unique<Grids>(*space_, e.island);
    grid = &slot->grid;
  }
  const detail::Vec2 a = grid->toGrid(e.from_snap), b = grid->toGrid(e.to_snap);
  if (grid->lineOfSight(a, b)) return detail::makePath(*grid, e, {a, b}).distance;
  std::vector<detail::Vec2> route = grid->gridSearch(a, b);
  if (route.empty()) return std::numeric_limits<float>::infinity();
  // Length between the caller's points (their snap legs included).
  float best = detail::makePath(*grid, e, grid->tighten(std::move(route))).distance;
  if (hint.size() > 2) {
    // The hint's bends, 2 pixels further from the inside of each turn.
    std::vector<detail::Vec2> h{a};
    for (size_t i = 1; i + 1 < hint.size(); ++i) {
      const detail::Vec2 p = grid->toGrid(hint[i]), prev = grid->toGrid(hint[i - 1]), next = grid->toGrid(hint[i + 1]);
      const detail::Vec2 in = (p - prev).normalized(), out = (next - p).normalized();
      const detail::Vec2 turn = out - in;
      h.push_back(turn.norm() > 1e-9 ? detail::Vec2(p - 2.0 * turn.normalized()) : p);
    }
    h.push_back(b);
    bool free = true;
    for (size_t i = 1; free && i < h.size(); ++i) free = grid->lineOfSight(h[i - 1], h[i]);
    if (free) best = std::min(best, detail::makePath(*grid, e, grid->tighten(std::move(h))).distance);
  }
  return best;
}

}  // namespace navbench::nav
