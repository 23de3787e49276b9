#pragma once
// SLING's goal estimate (torch-free): the current frame's keypoints matched
// to the goal image's, lifted to 3-D with the current depth, and the goal
// camera's pose recovered from those 3-D/2-D pairs by PnP with RANSAC. The
// answer is in the agent's own frame (no pose is read): how far the goal
// camera stands, in which direction, and which way it faces.
#include "perception/KeypointMatcher.h"

#include <opencv2/core.hpp>

namespace navbench::perception {

/// The simulator's pinhole camera in OpenCV's pixel convention (pixel
/// centres at integer coordinates): square pixels, f = (W / 2) / tan(HFOV / 2),
/// principal point at ((W - 1) / 2, (H - 1) / 2).
struct PinholeCamera {
  double f = 0.0, cx = 0.0, cy = 0.0;
  int width = 0, height = 0;
};
/// Throws navbench::Error for a non-positive size or an HFOV outside (0, 180).
PinholeCamera pinholeFromHfov(int width, int height, double hfov_deg);

struct GoalPoseConfig {
  int min_matches = 20;          ///< SLING's: fewer verified matches give no estimate
  int min_inliers = 12;          ///< PnP inliers below this give no estimate
  double max_distance_m = 4.0;   ///< SLING's: a farther estimate is rejected
  double reprojection_px = 4.0;  ///< PnP RANSAC inlier threshold at the goal image's size
  double max_depth_spread =
      0.05;                      ///< a keypoint whose 5x5 depths differ by more than this fraction is dropped (an edge)
  double min_spread = 0.01;      ///< the PnP inliers' convex hull must cover this fraction of the goal image
  double depth_tolerance = 0.1;  ///< with the goal's depth: an inlier agrees within this fraction of it
  double min_depth_agreement = 0.7;  ///< with the goal's depth: fewer agreeing inliers give no estimate
  int ransac_iterations = 200;
  double ransac_confidence = 0.99;
};

struct GoalPose {
  bool valid = false;
  int matches = 0;          ///< verified keypoint matches (the matcher's inliers; 0 below min_matches tentative ones)
  int inliers = 0;          ///< of them, PnP's (with usable depth)
  double distance_m = 0.0;  ///< rho: floor-plane distance from this camera to the goal camera
  double bearing = 0.0;     ///< phi, radians: direction of the goal camera, counter-clockwise (left) positive
  double heading = 0.0;     ///< radians: the goal camera's yaw relative to this one, left positive
  double forward_m = 0.0, left_m = 0.0;  ///< the goal camera's position: ahead and to the left, meters
  double spread = 0.0;                   ///< the PnP inliers' hull over the goal image's area
  double depth_agreement = 0.0;          ///< with the goal's depth: the fraction of inliers where it agrees
};

/// The goal camera's pose from `current` (this frame's keypoints, at the
/// size `camera` describes) and its depth (CV_32FC1 meters along the optical
/// axis, any size: keypoints are scaled to it; 0 = no geometry), against
/// `goal` (the goal image's keypoints, same size and detector) and, when not
/// empty, the goal's depth (CV_32FC1, any size), which the pose must agree
/// with. With `memo` (the frame's, may be null) the keypoint match is shared
/// (matchShared). Throws navbench::Error for a depth of another type or a
/// keypoint image size that is not the camera's.
GoalPose estimateGoalPose(const perception::KeypointMatcher& matcher, const perception::Features& current,
                          const cv::Mat& depth, const perception::Features& goal, const cv::Mat& goal_depth,
                          const PinholeCamera& camera, const GoalPoseConfig& config = {},
                          FrameMemo* memo = nullptr);

}  // namespace navbench::perception
