// The furniture clearance grid: an occupancy image per room, a distance
// transform for clearance and a flood fill from the doorways, so placement
// can refuse a piece that would cut a corridor.
#include "scenes/RoomGrid.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <deque>

namespace navbench::scenes {
namespace {
constexpr float kGrid = 0.05f;         // cell size, meters
constexpr float kCorridor = 0.25f;     // required clearance: 0.5 m wide corridors
}  // namespace

RoomGrid::RoomGrid(const FloorRect& f, const std::vector<FloorRect>& door_gaps) : f_(f) {
  nx_ = static_cast<int>(std::round(f.width() / kGrid));
  nz_ = static_cast<int>(std::round(f.depth() / kGrid));
  base_ = cv::Mat(nz_ + 2, nx_ + 2, CV_8UC1, cv::Scalar(0));
  base_(cv::Rect(1, 1, nx_, nz_)).setTo(255);
  // Doorway gaps in the border: 0.4 m deep slots beyond the wall.
  for (const FloorRect& g : door_gaps) mark(base_, g, 255, true);
}

void RoomGrid::mark(cv::Mat& img, const FloorRect& r, uint8_t value, bool allow_border) const {
  const int i0 = std::max(allow_border ? 0 : 1, static_cast<int>(std::floor((r.x0 - f_.x0) / kGrid)) + 1);
  const int i1 = std::min(allow_border ? nx_ + 1 : nx_, static_cast<int>(std::ceil((r.x1 - f_.x0) / kGrid)));
  const int j0 = std::max(allow_border ? 0 : 1, static_cast<int>(std::floor((r.z0 - f_.z0) / kGrid)) + 1);
  const int j1 = std::min(allow_border ? nz_ + 1 : nz_, static_cast<int>(std::ceil((r.z1 - f_.z0) / kGrid)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) img.at<uint8_t>(j, i) = value;
}

void RoomGrid::block(const FloorRect& r) { mark(base_, r, 0); }

cv::Mat RoomGrid::clearance(const cv::Mat& occ) const {
  cv::Mat dist;
  cv::distanceTransform(occ, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  dist = dist * kGrid - 0.5f * kGrid;
  return dist;
}

cv::Point RoomGrid::cell(const Eigen::Vector2f& p) const {
  return {std::clamp(static_cast<int>((p.x() - f_.x0) / kGrid) + 1, 1, nx_), std::clamp(static_cast<int>((p.y() - f_.z0) / kGrid) + 1, 1, nz_)};
}

Eigen::Vector2f RoomGrid::center(const cv::Point& c) const {
  return Eigen::Vector2f(f_.x0 + (c.x - 0.5f) * kGrid, f_.z0 + (c.y - 0.5f) * kGrid);
}

std::vector<cv::Point> RoomGrid::reachable(const FloorRect* extra, const std::vector<Eigen::Vector2f>& anchors,
                                           cv::Mat* clear_out) const {
  cv::Mat occ = base_.clone();
  if (extra) mark(occ, *extra, 0);
  const cv::Mat clear = clearance(occ);
  if (clear_out) *clear_out = clear;
  cv::Mat seen(occ.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> out;
  std::deque<cv::Point> queue;
  const cv::Point start = cell(anchors.front());
  if (clear.at<float>(start) < kCorridor) return {};
  queue.push_back(start);
  seen.at<uint8_t>(start) = 1;
  while (!queue.empty()) {
    const cv::Point p = queue.front();
    queue.pop_front();
    out.push_back(p);
    for (const cv::Point d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
      const cv::Point q = p + d;
      if (q.x < 1 || q.y < 1 || q.x > nx_ || q.y > nz_ || seen.at<uint8_t>(q) || clear.at<float>(q) < kCorridor) continue;
      seen.at<uint8_t>(q) = 1;
      queue.push_back(q);
    }
  }
  for (const Eigen::Vector2f& a : anchors) {
    if (!seen.at<uint8_t>(cell(a))) return {};
  }
  return out;
}

}  // namespace navbench::scenes
