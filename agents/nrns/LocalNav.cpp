#include "agents/nrns/LocalNav.h"

#include "agents/CameraModel.h"
#include "agents/GridDistance.h"
#include "agents/nrns/Ghosts.h"
#include "core/Error.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace navbench::nrns {

LocalMap::LocalMap(LocalMapConfig config) : config_(config) { reset(); }

void LocalMap::reset() {
  cells_ = cv::Mat(config_.size, config_.size, CV_8U, cv::Scalar(kUnseen));
  centred_ = false;
}

cv::Point LocalMap::cellOf(const Eigen::Vector3f& p) const {
  const float half = 0.5f * static_cast<float>(config_.size);
  return cv::Point(static_cast<int>(std::floor(half + (p.x() - origin_.x()) / config_.cell_m)),
                   static_cast<int>(std::floor(half + (p.z() - origin_.z()) / config_.cell_m)));
}

void LocalMap::add(const cv::Mat& depth, const sim::Pose& pose) {
  if (depth.empty() || depth.type() != CV_32FC1)
    fail("NRNS local map: depth must be a non-empty CV_32FC1 image, got {}x{} of type {}", depth.cols, depth.rows,
         depth.type());
  pose.requireFinite("NRNS local map");
  if (!centred_) {
    origin_ = pose.position;
    centred_ = true;
  }
  sim::CameraSpec camera = config_.camera;
  camera.width = depth.cols;
  camera.height = depth.rows;
  const double f = agents::focalPixels(camera);
  const Eigen::Vector3f fwd = pose.forward(), right(-fwd.z(), 0.0f, fwd.x());
  const int sw = std::min(config_.sample_width, depth.cols), sh = std::min(config_.sample_height, depth.rows);
  for (int j = 0; j < sh; ++j) {
    const double v = (j + 0.5) * depth.rows / sh;
    for (int i = 0; i < sw; ++i) {
      const double u = (i + 0.5) * depth.cols / sw;
      const float z = depth.at<float>(static_cast<int>(v), static_cast<int>(u));
      if (!(z > 0.0f) || z > config_.max_depth_m) continue;
      const float r = static_cast<float>((u - 0.5 * depth.cols) / f) * z;
      const float height = config_.camera_height_m + static_cast<float>((0.5 * depth.rows - v) / f) * z;
      const cv::Point c = cellOf(pose.position + fwd * z + right * r);
      if (c.x < 0 || c.y < 0 || c.x >= config_.size || c.y >= config_.size) continue;
      uint8_t& cell = cells_.at<uint8_t>(c);
      if (height >= config_.min_height_m && height <= config_.max_height_m) {
        cell = kObstacle;
      } else if (cell == kUnseen) {
        cell = kSeen;
      }
    }
  }
}

cv::Mat LocalMap::passable() const {
  cv::Mat blocked = cells_ == kObstacle;
  const int g = config_.grow_cells;
  if (g > 0) cv::dilate(blocked, blocked, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * g + 1, 2 * g + 1)));
  return blocked == 0;
}

sim::Action planStep(const LocalMap& map, const sim::Pose& pose, const Eigen::Vector3f& target,
                     const PlannerConfig& config) {
  const Eigen::Vector3f d = target - pose.position;
  if (std::hypot(d.x(), d.z()) <= config.arrive_m) return sim::Action::Stop;
  cv::Mat passable = map.passable();
  const cv::Point goal = map.cellOf(target), here = map.cellOf(pose.position);
  const cv::Rect inside(0, 0, passable.cols, passable.rows);
  if (!inside.contains(goal) || !inside.contains(here)) return sim::Action::Stop;
  passable.at<uint8_t>(goal) = 255;  // the target itself (it may be next to a wall)
  passable.at<uint8_t>(here) = 255;  // the agent stands where it stands
  const cv::Mat field = agents::fastMarching(passable, {goal});
  const std::vector<cv::Point> path = agents::descend(field, passable, here);
  if (path.empty()) return sim::Action::Stop;  // walled off on this map
  // Aim at the path's point lookahead_m on (or the target, if nearer).
  const size_t ahead = std::min(path.size() - 1, static_cast<size_t>(std::ceil(config.lookahead_m / map.config().cell_m)));
  const float cell = map.config().cell_m;
  const Eigen::Vector3f aim = path.size() - 1 <= ahead
                                  ? target
                                  : pose.position + Eigen::Vector3f((path[ahead].x - here.x) * cell, 0.0f,
                                                                    (path[ahead].y - here.y) * cell);
  const float error = sim::wrapAngle(sim::yawTowards(pose.position, aim) - pose.yaw);
  if (std::abs(error) > sim::degToRad(config.turn_threshold_deg))
    return error > 0 ? sim::Action::TurnLeft : sim::Action::TurnRight;
  return sim::Action::MoveForward;
}

}  // namespace navbench::nrns
