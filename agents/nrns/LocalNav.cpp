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
  pose.requireFinite("NRNS local map");
  if (!centred_) {
    origin_ = pose.position;
    centred_ = true;
  }
  const Eigen::Vector3f fwd = pose.forward(), right(-fwd.z(), 0.0f, fwd.x());
  const LocalMapConfig& c = config_;
  agents::forEachDepthPoint(depth, c.camera, c.sample_width, c.sample_height, c.max_depth_m, "NRNS local map",
                            [&](double right_slope, double up_slope, float z) {
    const float r = static_cast<float>(right_slope) * z;
    const float height = c.camera_height_m + static_cast<float>(up_slope) * z;
    const cv::Point cell = cellOf(pose.position + fwd * z + right * r);
    if (cell.x < 0 || cell.y < 0 || cell.x >= c.size || cell.y >= c.size) return;
    markCell(cells_.at<uint8_t>(cell), height >= c.min_height_m && height <= c.max_height_m);
  });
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
