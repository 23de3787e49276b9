#include "agents/bc/MetricMap.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::bc {

MetricMap::MetricMap(MetricMapConfig config) : config_(config) {
  if (config_.size < 2 || config_.extent_cells < config_.size || !(config_.cell_m > 0.0f))
    fail("metric map: size {} / extent {} cells of {} m are not usable", config_.size, config_.extent_cells,
         config_.cell_m);
  grid_.assign(static_cast<size_t>(config_.extent_cells) * static_cast<size_t>(config_.extent_cells), kUnknown);
}

void MetricMap::reset() {
  std::fill(grid_.begin(), grid_.end(), kUnknown);
  centred_ = false;
}

void MetricMap::reset(const Protocol& protocol) {
  reset();
  config_.camera.hfov_deg = protocol.hfov_deg;
  config_.camera_height = protocol.camera_height_m;
}

bool MetricMap::cellOf(float x, float z, int& row, int& col) const {
  const float half = 0.5f * static_cast<float>(config_.extent_cells);
  col = static_cast<int>(std::floor((x - origin_x_) / config_.cell_m + half));
  row = static_cast<int>(std::floor((z - origin_z_) / config_.cell_m + half));
  return row >= 0 && col >= 0 && row < config_.extent_cells && col < config_.extent_cells;
}

uint8_t MetricMap::at(float x, float z) const {
  int r = 0, c = 0;
  if (!centred_ || !cellOf(x, z, r, c)) return kUnknown;
  return grid_[static_cast<size_t>(r) * static_cast<size_t>(config_.extent_cells) + static_cast<size_t>(c)];
}

void MetricMap::add(const cv::Mat& depth, const sim::Pose& pose) {
  if (depth.empty() || depth.type() != CV_32FC1) fail("metric map: depth must be a non-empty CV_32FC1 image");
  if (!pose.isFinite()) fail("metric map: the pose is not finite");
  if (!centred_) {
    origin_x_ = pose.position.x();
    origin_z_ = pose.position.z();
    centred_ = true;
  }
  const Eigen::Vector3f fwd = pose.forward();
  const Eigen::Vector3f right = fwd.cross(Eigen::Vector3f::UnitY()).normalized();
  const float f = 0.5f * static_cast<float>(depth.cols) /
                  std::tan(0.5f * config_.camera.hfov_deg * static_cast<float>(M_PI) / 180.0f);
  const float cx = 0.5f * static_cast<float>(depth.cols), cy = 0.5f * static_cast<float>(depth.rows);
  const float sx = static_cast<float>(depth.cols) / static_cast<float>(config_.sample_width);
  const float sy = static_cast<float>(depth.rows) / static_cast<float>(config_.sample_height);
  const size_t extent = static_cast<size_t>(config_.extent_cells);
  for (int i = 0; i < config_.sample_width; ++i) {
    const float u = (static_cast<float>(i) + 0.5f) * sx;
    const int px = std::min(depth.cols - 1, static_cast<int>(u));
    const float slope = (u - cx) / f;  // x right per meter of depth
    // The column's ray on the floor plane: free up to its nearest obstacle,
    // or up to its farthest floor point when it meets none.
    float obstacle = INFINITY, floor = 0.0f;
    for (int j = 0; j < config_.sample_height; ++j) {
      const float v = (static_cast<float>(j) + 0.5f) * sy;
      const float z = depth.ptr<float>(std::min(depth.rows - 1, static_cast<int>(v)))[px];
      if (!(z > 0.0f) || z > config_.max_depth) continue;
      const float height = config_.camera_height - (v - cy) / f * z;  // image y is down
      if (height > config_.max_height) continue;
      const Eigen::Vector3f p = pose.position + z * fwd + slope * z * right;
      int r = 0, c = 0;
      if (!cellOf(p.x(), p.z(), r, c)) continue;
      uint8_t& cell = grid_[static_cast<size_t>(r) * extent + static_cast<size_t>(c)];
      if (height >= config_.min_height) {
        cell = kOccupied;
        obstacle = std::min(obstacle, z);
      } else {
        if (cell == kUnknown) cell = kFree;
        floor = std::max(floor, z);
      }
    }
    const float reach = std::isfinite(obstacle) ? obstacle : floor;  // depth along the optical axis
    const float step = 0.5f * config_.cell_m / std::sqrt(1.0f + slope * slope);
    for (float z = step; z < reach - 2.0f * step; z += step) {
      const Eigen::Vector3f p = pose.position + z * fwd + slope * z * right;
      int r = 0, c = 0;
      if (!cellOf(p.x(), p.z(), r, c)) break;
      uint8_t& cell = grid_[static_cast<size_t>(r) * extent + static_cast<size_t>(c)];
      if (cell == kUnknown) cell = kFree;
    }
  }
}

void MetricMap::egocentric(const sim::Pose& pose, uint8_t* out) const {
  const int n = config_.size;
  const Eigen::Vector3f fwd = pose.forward();
  const Eigen::Vector3f right = fwd.cross(Eigen::Vector3f::UnitY()).normalized();
  for (int r = 0; r < n; ++r) {
    const float ahead = (0.5f * static_cast<float>(n) - static_cast<float>(r) - 0.5f) * config_.cell_m;
    for (int c = 0; c < n; ++c) {
      const float side = (static_cast<float>(c) + 0.5f - 0.5f * static_cast<float>(n)) * config_.cell_m;
      const Eigen::Vector3f p = pose.position + ahead * fwd + side * right;
      out[static_cast<size_t>(r) * static_cast<size_t>(n) + static_cast<size_t>(c)] = at(p.x(), p.z());
    }
  }
}

}  // namespace navbench::bc
