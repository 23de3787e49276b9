#include "agents/DetWorker.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::agents {

namespace {

void checkDepth(const cv::Mat& depth) {
  if (depth.empty() || depth.type() != CV_32FC1)
    fail("Det worker: depth must be a non-empty CV_32FC1 image in meters (got {}x{}, type {})", depth.cols,
         depth.rows, depth.type());
}

}  // namespace

double detWindowDepth(const cv::Mat& depth, const DetWorkerConfig& c) {
  checkDepth(depth);
  // Python-style slice bounds: depth[int(0.3 H):, int(0.3 W):int(0.6 W)].
  const int top = static_cast<int>(c.window_top * depth.rows);
  const int left = static_cast<int>(c.window_left * depth.cols);
  const int right = static_cast<int>(c.window_right * depth.cols);
  if (top >= depth.rows || left >= right) return 0.0;
  return cv::mean(depth(cv::Range(top, depth.rows), cv::Range(left, right)))[0];
}

DetActions detWorkerActions(const Click& click, const cv::Mat& depth, const DetWorkerConfig& c) {
  checkDepth(depth);
  if (!std::isfinite(click.u) || !std::isfinite(click.v))
    fail("Det worker: click ({}, {}) is not finite", click.u, click.v);
  const double w = depth.cols, h = depth.rows;
  DetActions out;
  if (std::fabs(click.u - w / 2) > c.turn_band * w)
    out.actions[out.count++] = click.u < w / 2 ? sim::Action::TurnLeft : sim::Action::TurnRight;
  if (click.v <= c.forward_max_v * h && detWindowDepth(depth, c) > c.min_clearance)
    out.actions[out.count++] = sim::Action::MoveForward;
  return out;
}

}  // namespace navbench::agents
