#pragma once
// Agent pose in Habitat's conventions: Y up, meters, the agent looks along -Z
// at yaw 0, yaw turns counter-clockwise seen from above (+Y), i.e. TURN_LEFT
// increases yaw. Quaternions are stored [x, y, z, w] as in episode files.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>

namespace navbench::sim {

struct Pose {
  /// Where the agent's feet touch the floor (meters, world frame).
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  /// Heading about +Y in radians; 0 looks along -Z.
  float yaw = 0.0f;

  /// Unit horizontal direction the agent faces.
  Eigen::Vector3f forward() const;
  /// Rotation as quaternion [x, y, z, w] (pure rotation about +Y).
  std::array<float, 4> quaternionXYZW() const;
  /// Builds a pose from a position and a quaternion [x, y, z, w]. The yaw is
  /// taken from where the quaternion sends -Z, projected on the floor plane,
  /// so slightly tilted rotations from other tools still work.
  static Pose fromQuaternion(const Eigen::Vector3f& position, const std::array<float, 4>& xyzw);
  /// True when position and yaw are all finite.
  bool isFinite() const;
  /// Throws navbench::Error naming `what` when the pose holds NaN or inf.
  void requireFinite(const std::string& what) const;
};

/// Wraps an angle to (-pi, pi].
float wrapAngle(float radians);
/// Heading (yaw) that looks from `from` towards `to` on the floor plane.
float yawTowards(const Eigen::Vector3f& from, const Eigen::Vector3f& to);

constexpr float kPi = 3.14159265358979323846f;
inline float degToRad(float deg) { return deg * kPi / 180.0f; }
inline float radToDeg(float rad) { return rad * 180.0f / kPi; }

}  // namespace navbench::sim
