#pragma once
// The simulator camera as a pinhole (the click rule, demos/ and their users): square
// pixels, f = (W/2) / tan(HFOV/2), principal point at the image centre, row 0
// at the top; the camera sits camera_height above the feet and looks along
// the pose's forward direction.
#include "sim/Pose.h"
#include "sim/Renderer.h"

#include <Eigen/Core>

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

/// True when `p` lies right of the heading of `pose` (seen from above).
inline bool rightOfHeading(const sim::Pose& pose, const Eigen::Vector3f& p) {
  const Eigen::Vector3f f = pose.forward(), d = p - pose.position;
  return -f.z() * d.x() + f.x() * d.z() >= 0.0f;  // d . right, right = (-f.z, f.x) in (x, z)
}

}  // namespace navbench::agents
