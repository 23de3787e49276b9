#pragma once
// The simulator camera as a pinhole (the click rule, demos/ and their users): square
// pixels, f = (W/2) / tan(HFOV/2), principal point at the image centre, row 0
// at the top; the camera sits camera_height above the feet and looks along
// the pose's forward direction.
#include "sim/Pose.h"
#include "sim/Renderer.h"

#include "core/Error.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

namespace navbench::agents {

/// Where a world point lands in the image.
struct Projection {
  double u = 0.0, v = 0.0;  ///< pixels (u right, v down)
  double z = 0.0;           ///< meters along the optical axis (<= 0: behind the camera)
  bool inImage(int width, int height) const { return z > 0.0 && u >= 0 && v >= 0 && u < width && v < height; }
};

inline double focalPixels(const sim::CameraSpec& camera) {
  return 0.5 * camera.width / std::tan(0.5 * camera.hfov_deg * M_PI / 180.0);
}

/// Projects world point `p` (meters) seen from `pose` with the camera
/// `camera_height` above the feet.
inline Projection project(const Eigen::Vector3f& p, const sim::Pose& pose, float camera_height,
                          const sim::CameraSpec& camera) {
  const Eigen::Vector3d eye = pose.position.cast<double>() + Eigen::Vector3d(0, camera_height, 0);
  const Eigen::Vector3d fwd = pose.forward().cast<double>();
  const Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d d = p.cast<double>() - eye;
  Projection out;
  out.z = d.dot(fwd);
  if (out.z <= 1e-6) return out;
  const double f = focalPixels(camera);
  out.u = 0.5 * camera.width + f * d.dot(right) / out.z;
  out.v = 0.5 * camera.height - f * d.y() / out.z;
  return out;
}

/// Back-projects a depth image (CV_32FC1 meters along the optical axis, 0 =
/// nothing) taken with `camera`'s field of view (its size is the image's):
/// for the pixels at the centres of a
/// samples_w x samples_h grid that hit something within max_depth, calls
/// fn(right_slope, up_slope, z): the pixel ray's right and up offsets per
/// meter along the optical axis, and its depth z, so the point lies z *
/// right_slope right of the axis and z * up_slope above the camera. Throws
/// navbench::Error naming `what` for another image type.
template <typename Fn>
void forEachDepthPoint(const cv::Mat& depth, sim::CameraSpec camera, int samples_w, int samples_h, float max_depth,
                       const char* what, Fn&& fn) {
  if (depth.empty() || depth.type() != CV_32FC1)
    fail("{}: depth must be a non-empty CV_32FC1 image, got {}x{} of type {}", what, depth.cols, depth.rows,
         depth.type());
  camera.width = depth.cols;
  camera.height = depth.rows;
  const double f = focalPixels(camera);
  const int sw = std::min(samples_w, depth.cols), sh = std::min(samples_h, depth.rows);
  for (int j = 0; j < sh; ++j) {
    const double v = (j + 0.5) * depth.rows / sh;  // the sample's pixel centre
    for (int i = 0; i < sw; ++i) {
      const double u = (i + 0.5) * depth.cols / sw;
      const float z = depth.at<float>(static_cast<int>(v), static_cast<int>(u));
      if (!(z > 0.0f) || z > max_depth) continue;
      fn((u - 0.5 * depth.cols) / f, (0.5 * depth.rows - v) / f, z);
    }
  }
}

/// True when `p` lies right of the heading of `pose` (seen from above).
inline bool rightOfHeading(const sim::Pose& pose, const Eigen::Vector3f& p) {
  const Eigen::Vector3f f = pose.forward(), d = p - pose.position;
  return -f.z() * d.x() + f.x() * d.z() >= 0.0f;  // d . right, right = (-f.z, f.x) in (x, z)
}

}  // namespace navbench::agents
