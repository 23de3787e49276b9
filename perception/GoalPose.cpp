#include "perception/GoalPose.h"

#include "core/Error.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace navbench::perception {

namespace {

/// The depth at (x, y) when its 5x5 neighbourhood lies on one surface (all
/// within `spread` times the centre's depth); 0 otherwise. Corners sit on
/// object edges, where one pixel's depth may belong to the background.
float surfaceDepth(const cv::Mat& depth, int x, int y, double spread) {
  constexpr int kReach = 2;
  if (x < kReach || y < kReach || x >= depth.cols - kReach || y >= depth.rows - kReach) return 0.0f;
  const float z = depth.at<float>(y, x);
  if (!(z > 0.0f && std::isfinite(z))) return 0.0f;
  for (int dy = -kReach; dy <= kReach; ++dy)
    for (int dx = -kReach; dx <= kReach; ++dx)
      if (!(std::abs(depth.at<float>(y + dy, x + dx) - z) <= spread * z)) return 0.0f;
  return z;
}

}  // namespace

PinholeCamera pinholeFromHfov(int width, int height, double hfov_deg) {
  if (width < 1 || height < 1) fail("pinhole camera: size {}x{} must be positive", width, height);
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) fail("pinhole camera: hfov {} degrees is outside (0, 180)", hfov_deg);
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.f = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

GoalPose estimateGoalPose(const perception::KeypointMatcher& matcher, const perception::Features& current,
                          const cv::Mat& depth, const perception::Features& goal, const cv::Mat& goal_depth,
                          const PinholeCamera& camera, const GoalPoseConfig& config, FrameMemo* memo) {
  if (depth.type() != CV_32FC1 || depth.empty()) fail("goal pose: depth must be a non-empty CV_32FC1 image");
  if (!goal_depth.empty() && goal_depth.type() != CV_32FC1) fail("goal pose: the goal depth must be CV_32FC1");
  if (current.image_size != cv::Size(camera.width, camera.height) || goal.image_size != current.image_size)
    fail("goal pose: keypoints of {}x{} and {}x{} images, camera {}x{}", current.image_size.width,
         current.image_size.height, goal.image_size.width, goal.image_size.height, camera.width, camera.height);
  GoalPose out;
  // Fewer than min_matches tentative matches cannot give min_matches inliers:
  // the matcher skips their geometry (its bound is tentative / saturation).
  const double bound = std::min(1.0, static_cast<double>(config.min_matches) / matcher.config().inlier_saturation);
  const perception::MatchResult m = perception::matchShared(matcher, current, goal, bound, memo);
  out.matches = m.inliers;
  if (m.inliers < config.min_matches) return out;

  // Current keypoints lifted to 3-D in this camera's frame (x right, y down,
  // z forward), paired with the goal image's pixels.
  const double sx = static_cast<double>(depth.cols) / camera.width,
               sy = static_cast<double>(depth.rows) / camera.height;
  const double gx = static_cast<double>(goal_depth.cols) / camera.width,
               gy = static_cast<double>(goal_depth.rows) / camera.height;
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (size_t k = 0; k < m.points_a.size(); ++k) {
    const cv::Point2f& p = m.points_a[k];
    const float z = surfaceDepth(depth, static_cast<int>(std::lround(p.x * sx)),
                                 static_cast<int>(std::lround(p.y * sy)), config.max_depth_spread);
    if (!(z > 0.0f)) continue;
    object.emplace_back(static_cast<float>((p.x - camera.cx) / camera.f * z),
                        static_cast<float>((p.y - camera.cy) / camera.f * z), z);
    image.push_back(m.points_b[k]);
  }
  if (static_cast<int>(object.size()) < std::max(config.min_inliers, 6)) return out;

  const cv::Matx33d K(camera.f, 0, camera.cx, 0, camera.f, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec, inliers;
  // OpenCV's RANSAC draws from a fixed seed: the same input gives the same pose.
  const bool ok = cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, config.ransac_iterations,
                                     static_cast<float>(config.reprojection_px), config.ransac_confidence, inliers,
                                     cv::SOLVEPNP_EPNP);
  out.inliers = inliers.rows;
  if (!ok || inliers.rows < config.min_inliers) return out;
  // Refined on the inliers by Levenberg-Marquardt from the RANSAC pose.
  std::vector<cv::Point3f> in_object;
  std::vector<cv::Point2f> in_image;
  for (int i = 0; i < inliers.rows; ++i) {
    const int k = inliers.at<int>(i);
    in_object.push_back(object[static_cast<size_t>(k)]);
    in_image.push_back(image[static_cast<size_t>(k)]);
  }
  cv::solvePnPRefineLM(in_object, in_image, K, cv::noArray(), rvec, tvec);
  // A small cluster of inliers (one picture, say) pins the pose poorly and
  // is how a repeated object matches: ask for a spread.
  std::vector<cv::Point2f> hull;
  cv::convexHull(in_image, hull);
  out.spread = cv::contourArea(hull) / (static_cast<double>(camera.width) * camera.height);
  if (out.spread < config.min_spread) return out;

  // x_goal = R x_current + t: the goal camera's centre here is -R^T t, its
  // optical axis R^T e_z.
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  const cv::Vec3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  const cv::Vec3d centre = -(R.t() * t);
  const cv::Vec3d axis = R.t() * cv::Vec3d(0, 0, 1);
  if (!(std::isfinite(centre[0]) && std::isfinite(centre[2]))) return out;
  // With the goal's depth: the inliers, moved into the goal camera, must lie
  // at the depth the goal image shows (a repeated texture can give a
  // consistent but wrong set of matches; its pose puts them elsewhere).
  if (!goal_depth.empty()) {
    int agree = 0, seen = 0;
    for (size_t i = 0; i < in_object.size(); ++i) {
      const cv::Vec3d x = R * cv::Vec3d(in_object[i].x, in_object[i].y, in_object[i].z) + t;
      const float z = surfaceDepth(goal_depth, static_cast<int>(std::lround(in_image[i].x * gx)),
                                   static_cast<int>(std::lround(in_image[i].y * gy)), config.max_depth_spread);
      if (!(z > 0.0f)) continue;
      ++seen;
      agree += std::abs(x[2] - z) <= config.depth_tolerance * z ? 1 : 0;
    }
    out.depth_agreement = seen > 0 ? static_cast<double>(agree) / seen : 0.0;
    if (out.depth_agreement < config.min_depth_agreement) return out;
  }
  out.forward_m = centre[2];
  out.left_m = -centre[0];
  out.distance_m = std::hypot(centre[0], centre[2]);
  out.bearing = std::atan2(-centre[0], centre[2]);
  out.heading = std::atan2(-axis[0], axis[2]);
  out.valid = out.distance_m < config.max_distance_m;
  return out;
}

}  // namespace navbench::perception
