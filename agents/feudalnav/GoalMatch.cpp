#include "agents/feudalnav/GoalMatch.h"

#include "perception/GoalPose.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace navbench::feudalnav {

GoalEvidence goalEvidence(const perception::KeypointMatcher& matcher, const perception::Features& current, const cv::Mat& depth,
                          const perception::Features& goal, const GoalConfig& config, double min_confidence,
                          FrameMemo* memo) {
  GoalEvidence e;
  e.median_depth = std::numeric_limits<double>::infinity();
  const perception::MatchResult m = perception::matchShared(matcher, current, goal, min_confidence, memo);
  if (m.inliers < config.min_inliers) return e;
  e.confidence = m.confidence;
  e.inliers = m.inliers;
  const cv::Size size = current.image_size;
  const double sx = static_cast<double>(depth.cols) / size.width, sy = static_cast<double>(depth.rows) / size.height;
  std::vector<float> depths;
  cv::Point2f sum(0.0f, 0.0f);
  for (const cv::Point2f& p : m.points_a) {
    sum += p;
    const int x = std::clamp(static_cast<int>(p.x * sx), 0, depth.cols - 1);
    const int y = std::clamp(static_cast<int>(p.y * sy), 0, depth.rows - 1);
    const float d = depth.at<float>(y, x);
    if (d > 0.0f) depths.push_back(d);  // 0: no geometry
  }
  e.mean_point = sum * (1.0f / static_cast<float>(m.points_a.size()));
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
    e.median_depth = depths[depths.size() / 2];
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(m.points_a, hull);
  e.area_ratio = cv::contourArea(hull) / (static_cast<double>(size.width) * size.height);
  return e;
}

double goalPoseDistance(const perception::KeypointMatcher& matcher, const perception::Features& current,
                        const cv::Mat& depth, const perception::Features& goal, const cv::Mat& goal_depth,
                        const GoalConfig& config, double hfov_deg, FrameMemo* memo) {
  const perception::PinholeCamera camera = perception::pinholeFromHfov(config.match_width, config.match_height, hfov_deg);
  const perception::GoalPose p = perception::estimateGoalPose(matcher, current, depth, goal, goal_depth, camera, {}, memo);
  return p.valid ? p.distance_m : std::numeric_limits<double>::infinity();
}

bool goalStops(const GoalEvidence& e, const GoalConfig& c) {
  return e.inliers > 0 && e.confidence >= c.alpha_m && (e.median_depth <= c.stop_depth_m || e.area_ratio >= c.psi);
}

bool goalOverrides(const GoalEvidence& e, const GoalConfig& c) { return e.inliers > 0 && e.confidence >= c.alpha_k; }

perception::KeypointMatcherConfig goalMatcherConfig(const GoalConfig& config) {
  perception::KeypointMatcherConfig k;
  k.detector = perception::detectorFromName(config.detector, "goal config: detector");
  k.filter = perception::matchFilterFromName(config.filter, "goal config: filter");
  k.max_features = config.max_features;
  k.inlier_saturation = config.inlier_saturation;
  return k;
}

}  // namespace navbench::feudalnav
