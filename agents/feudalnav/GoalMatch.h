#pragma once
// FeudalNav's goal recognition (torch-free): the current frame's keypoints
// matched against the goal image's (KeypointMatcher.h, both at
// GoalConfig's match size), reduced to what the stop rule and the waypoint
// override read (FeudalNavConfig.h, GoalConfig).
#include "agents/feudalnav/FeudalNavConfig.h"
#include "perception/KeypointMatcher.h"

#include <opencv2/core.hpp>

namespace navbench::feudalnav {

struct GoalEvidence {
  double confidence = 0.0;   ///< the matcher's; 0 below GoalConfig::min_inliers
  int inliers = 0;
  double median_depth = 0.0; ///< meters at the matched keypoints of the current frame; +inf without a match
  double area_ratio = 0.0;   ///< psi: the matched keypoints' convex hull over the image area
  cv::Point2f mean_point;    ///< mean matched keypoint in the current frame, pixels of the match size
};

/// The evidence of `current` (keypoints of the current frame) against
/// `goal`; `depth` is the current frame's depth (CV_32FC1 meters, any size:
/// keypoints are scaled to it). A match that cannot reach `min_confidence`
/// skips the geometric check and returns no evidence (the agent passes the
/// lower of alpha_k and alpha_m: below it neither rule reads the evidence).
/// With `memo` (the frame's, may be null) the match is shared (matchShared).
GoalEvidence goalEvidence(const perception::KeypointMatcher& matcher, const perception::Features& current, const cv::Mat& depth,
                          const perception::Features& goal, const GoalConfig& config, double min_confidence = 0.0,
                          FrameMemo* memo = nullptr);

/// The goal camera's floor-plane distance estimated from the match
/// (perception/GoalPose.h: PnP on the current frame's depth, its inliers
/// checked against the goal's depth; SLING's settings), or +inf without a
/// valid estimate. `current` and `goal` are at config's match size; the
/// camera is the protocol's (`hfov_deg`). feudalnav+posecheck's test.
double goalPoseDistance(const perception::KeypointMatcher& matcher, const perception::Features& current,
                        const cv::Mat& depth, const perception::Features& goal, const cv::Mat& goal_depth,
                        const GoalConfig& config, double hfov_deg, FrameMemo* memo = nullptr);

/// The stop rule: confidence >= alpha_m and (median depth <= stop_depth_m
/// or area ratio >= psi).
bool goalStops(const GoalEvidence& e, const GoalConfig& config);
/// The override: confidence >= alpha_k.
bool goalOverrides(const GoalEvidence& e, const GoalConfig& config);

/// The matcher goal recognition uses (GoalConfig's detector, filter, max_features, inlier_saturation).
perception::KeypointMatcherConfig goalMatcherConfig(const GoalConfig& config);

}  // namespace navbench::feudalnav
