#include "agents/nrns/Ghosts.h"

#include "agents/CameraModel.h"
#include "agents/GridDistance.h"
#include "core/Error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

namespace navbench::nrns {

cv::Mat egocentricMap(const cv::Mat& depth, const EgoMapConfig& c) {
  cv::Mat map(c.size, c.size, CV_8U, cv::Scalar(kUnseen));
  const double half = 0.5 * c.size;
  agents::forEachDepthPoint(depth, c.camera, c.sample_width, c.sample_height, c.max_depth_m, "NRNS ego map",
                            [&](double right_slope, double up_slope, float z) {
    const double height = c.camera_height_m + up_slope * z;
    const int col = static_cast<int>(std::floor(half + right_slope * z / c.cell_m));
    const int row = static_cast<int>(std::floor(half - z / c.cell_m));
    if (col < 0 || row < 0 || col >= c.size || row >= c.size) return;
    markCell(map.at<uint8_t>(row, col), height >= c.min_height_m && height <= c.max_height_m);
  });
  return map;
}

namespace {

/// Fast marching from the centre of an empty size x size map: the ratio's
/// denominator, so that the method's small directional bias cancels. The
/// same for every node, so made once per size (agents share it across
/// threads).
const cv::Mat& openMarch(int size) {
  static std::mutex mutex;
  static std::map<int, cv::Mat> made;
  std::lock_guard<std::mutex> lock(mutex);
  cv::Mat& m = made[size];
  if (m.empty()) m = agents::fastMarching(cv::Mat(size, size, CV_8U, cv::Scalar(255)), {cv::Point(size / 2, size / 2)});
  return m;
}

}  // namespace

std::vector<Ghost> ghostsOf(const cv::Mat& egomap, float cell_m, const GhostConfig& g) {
  if (egomap.empty() || egomap.type() != CV_8UC1 || egomap.rows != egomap.cols)
    fail("NRNS ghosts: the ego map must be a square CV_8U image, got {}x{}", egomap.cols, egomap.rows);
  // Passable: everything but obstacles grown by the body's radius; the
  // agent's own cell always (it stands there).
  cv::Mat blocked = egomap == kObstacle;
  const int grow = static_cast<int>(std::ceil(g.body_radius_m / cell_m));
  if (grow > 0)
    cv::dilate(blocked, blocked, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow + 1, 2 * grow + 1)));
  cv::Mat passable = blocked == 0;
  const cv::Point agent(egomap.cols / 2, egomap.rows / 2);
  passable.at<uint8_t>(agent) = 255;
  const cv::Mat dist = agents::fastMarching(passable, {agent});
  const cv::Mat& open = openMarch(egomap.rows);
  const float inf = std::numeric_limits<float>::infinity();
  // Walking over obstacle-free distance to the point `range` out along `angle`.
  const auto ratio = [&](float angle, float range) {
    const float cells = range / cell_m;
    const cv::Point p(static_cast<int>(std::lround(agent.x - std::sin(angle) * cells)),
                      static_cast<int>(std::lround(agent.y - std::cos(angle) * cells)));
    if (p.x < 0 || p.y < 0 || p.x >= egomap.cols || p.y >= egomap.rows) return inf;
    const float walk = dist.at<float>(p);
    return std::isfinite(walk) ? walk / open.at<float>(p) : inf;
  };
  std::vector<Ghost> out;
  const float limit = g.check_limit_deg * static_cast<float>(M_PI) / 180.0f;
  for (float deg : g.angles_deg) {
    Ghost ghost;
    ghost.angle_rad = deg * static_cast<float>(M_PI) / 180.0f;
    ghost.distance_m = g.distance_m;
    const float checked = std::clamp(ghost.angle_rad, -limit, limit);
    ghost.far_ratio = ratio(checked, g.far_m);
    ghost.near_ratio = ratio(checked, g.near_m);
    ghost.valid = ghost.far_ratio < g.far_ratio || ghost.near_ratio < g.near_ratio;
    out.push_back(ghost);
  }
  if (g.turnaround) {
    Ghost back;
    back.angle_rad = static_cast<float>(M_PI);
    back.distance_m = g.distance_m;
    back.valid = true;
    out.push_back(back);
  }
  return out;
}

}  // namespace navbench::nrns
