#include "sim/Pose.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::sim {

Eigen::Vector3f Pose::forward() const {
  return Eigen::Vector3f(-std::sin(yaw), 0.0f, -std::cos(yaw));
}

std::array<float, 4> Pose::quaternionXYZW() const {
  return {0.0f, std::sin(yaw * 0.5f), 0.0f, std::cos(yaw * 0.5f)};
}

Pose Pose::fromQuaternion(const Eigen::Vector3f& position, const std::array<float, 4>& q) {
  Eigen::Quaternionf rot(q[3], q[0], q[1], q[2]);
  if (!std::isfinite(rot.norm()) || rot.norm() < 1e-6f) {
    fail("rotation [{}, {}, {}, {}] is not a valid quaternion", q[0], q[1], q[2], q[3]);
  }
  rot.normalize();
  const Eigen::Vector3f f = rot * Eigen::Vector3f(0.0f, 0.0f, -1.0f);
  Pose pose;
  pose.position = position;
  pose.yaw = std::atan2(-f.x(), -f.z());
  return pose;
}

bool Pose::isFinite() const { return position.allFinite() && std::isfinite(yaw); }

void Pose::requireFinite(const std::string& what) const {
  if (!isFinite()) {
    fail("{}: pose is not finite (position {}, {}, {}; yaw {})", what, position.x(), position.y(),
         position.z(), yaw);
  }
}

float wrapAngle(float a) {
  a = std::fmod(a + kPi, 2.0f * kPi);
  if (a <= 0.0f) a += 2.0f * kPi;
  return a - kPi;
}

float yawTowards(const Eigen::Vector3f& from, const Eigen::Vector3f& to) {
  const Eigen::Vector3f d = to - from;
  return std::atan2(-d.x(), -d.z());
}

}  // namespace navbench::sim
