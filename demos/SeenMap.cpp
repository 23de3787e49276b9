#include "demos/SeenMap.h"

#include "agents/CameraModel.h"

#include <algorithm>
#include <cmath>

namespace navbench::demos {

SeenMap::SeenMap(const nav::NavigableSpace& space, int island, float max_range, float near)
    : space_(&space), island_(island), max_range_(max_range), near_(near),
      seen_(static_cast<size_t>(space.cols()) * space.rows(), 0) {}

void SeenMap::observe(const sim::Pose& pose, const cv::Mat& depth, const sim::CameraSpec& camera) {
  if (depth.empty()) return;
  const double half_fov = 0.5 * camera.hfov_deg * M_PI / 180.0;
  const double f = agents::focalPixels(camera);
  const int row = depth.rows / 2;
  const Eigen::Vector3f fwd = pose.forward();
  const Eigen::Vector2d ahead(fwd.x(), fwd.z()), right(-fwd.z(), fwd.x());
  const int level = space_->islands()[static_cast<size_t>(island_)].level;
  for (int32_t ci : space_->islandCells(island_)) {
    if (seen_[static_cast<size_t>(ci)]) continue;
    const Eigen::Vector3f c = space_->cellCenter(level, ci % space_->cols(), ci / space_->cols());
    const Eigen::Vector2d d(c.x() - pose.position.x(), c.z() - pose.position.z());
    const double dist = d.norm();
    if (dist > max_range_) continue;
    if (dist <= near_) {
      seen_[static_cast<size_t>(ci)] = 1;
      ++seen_count_;
      continue;
    }
    const double z = d.dot(ahead), x = d.dot(right);
    if (z <= 0.05 || std::atan2(std::fabs(x), z) > half_fov) continue;
    const int u = std::clamp(static_cast<int>(0.5 * depth.cols + f * x / z * depth.cols / camera.width), 0, depth.cols - 1);
    const float wall = depth.at<float>(row, u);
    if (wall > 0.0f && z > wall + 0.05) continue;  // behind what the camera sees
    seen_[static_cast<size_t>(ci)] = 1;
    ++seen_count_;
  }
}

double SeenMap::coverage() const {
  const size_t n = space_->islandCells(island_).size();
  return n ? static_cast<double>(seen_count_) / static_cast<double>(n) : 0.0;
}

std::vector<int32_t> SeenMap::frontier() const {
  std::vector<int32_t> out;
  const int cols = space_->cols();
  const int level = space_->islands()[static_cast<size_t>(island_)].level;
  for (int32_t ci : space_->islandCells(island_)) {
    if (!seen_[static_cast<size_t>(ci)]) continue;
    const int c = ci % cols, r = ci / cols;
    bool edge = false;
    for (int dr = -1; dr <= 1 && !edge; ++dr)
      for (int dc = -1; dc <= 1 && !edge; ++dc)
        if ((dr || dc) && space_->islandAt(level, c + dc, r + dr) == island_ &&
            !seen_[static_cast<size_t>((r + dr) * cols + c + dc)])
          edge = true;
    if (edge) out.push_back(ci);
  }
  return out;
}

}  // namespace navbench::demos
