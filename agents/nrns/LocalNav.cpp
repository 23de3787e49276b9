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

cv::Mat LocalMap::passable() const { return passable(cv::Rect(0, 0, cells_.cols, cells_.rows)); }

cv::Mat LocalMap::passable(cv::Rect window) const {
  // Obstacles just outside the window still grow into it.
  const int g = config_.grow_cells;
  const cv::Rect all(0, 0, cells_.cols, cells_.rows);
  window &= all;
  const cv::Rect grown = cv::Rect(window.x - g, window.y - g, window.width + 2 * g, window.height + 2 * g) & all;
  cv::Mat blocked = cells_(grown) == kObstacle;
  if (g > 0) cv::dilate(blocked, blocked, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * g + 1, 2 * g + 1)));
  return blocked(window - grown.tl()) == 0;
}

sim::Action planStep(const LocalMap& map, const sim::Pose& pose, const Eigen::Vector3f& target,
                     const PlannerConfig& config) {
  const Eigen::Vector3f d = target - pose.position;
  if (std::hypot(d.x(), d.z()) <= config.arrive_m) return sim::Action::Stop;
  const cv::Point goal = map.cellOf(target), here = map.cellOf(pose.position);
  const cv::Rect inside(0, 0, map.config().size, map.config().size);
  if (!inside.contains(goal) || !inside.contains(here)) return sim::Action::Stop;
  const int margin = static_cast<int>(std::ceil(config.window_margin_m / map.config().cell_m));
  const cv::Point low(std::min(goal.x, here.x) - margin, std::min(goal.y, here.y) - margin);
  const cv::Point high(std::max(goal.x, here.x) + margin + 1, std::max(goal.y, here.y) + margin + 1);
  const cv::Rect window = cv::Rect(low, high) & inside;
  cv::Mat passable = map.passable(window);
  const cv::Point g = goal - window.tl(), h = here - window.tl();
  passable.at<uint8_t>(g) = 255;  // the target itself (it may be next to a wall)
  passable.at<uint8_t>(h) = 255;  // the agent stands where it stands
  const cv::Mat field = agents::fastMarching(passable, {g});
  const std::vector<cv::Point> path = agents::descend(field, passable, h);
  if (path.empty()) return sim::Action::Stop;  // walled off on this map
  // Aim at the path's point lookahead_m on (or the target, if nearer).
  const size_t ahead = std::min(path.size() - 1, static_cast<size_t>(std::ceil(config.lookahead_m / map.config().cell_m)));
  const float cell = map.config().cell_m;
  const Eigen::Vector3f aim = path.size() - 1 <= ahead
                                  ? target
                                  : pose.position + Eigen::Vector3f((path[ahead].x - h.x) * cell, 0.0f,
                                                                    (path[ahead].y - h.y) * cell);
  const float error = sim::wrapAngle(sim::yawTowards(pose.position, aim) - pose.yaw);
  if (std::abs(error) > sim::degToRad(config.turn_threshold_deg))
    return error > 0 ? sim::Action::TurnLeft : sim::Action::TurnRight;
  return sim::Action::MoveForward;
}

}  // namespace navbench::nrns
