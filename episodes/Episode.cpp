#include "episodes/Episode.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::episodes {

std::string Split::name() const {
  return fmt::format("{}/{}", pathTypeName(path_type), difficultyName(difficulty));
}

std::optional<Difficulty> difficultyFor(double geodesic, const ClassificationRules& rules) {
  if (!std::isfinite(geodesic) || geodesic < rules.min_geodesic || geodesic > rules.max_geodesic) {
    return std::nullopt;
  }
  if (geodesic < rules.medium_from) return Difficulty::Easy;
  if (geodesic < rules.hard_from) return Difficulty::Medium;
  return Difficulty::Hard;
}

PathType pathTypeFor(double ratio, double heading_difference_deg, const ClassificationRules& rules) {
  return (ratio < rules.straight_max_ratio && heading_difference_deg <= rules.straight_max_heading_deg)
             ? PathType::Straight
             : PathType::Curved;
}

double distanceRatio(double geodesic, double euclidean) { return geodesic / (euclidean + 1e-5); }

double headingDifferenceDeg(double yaw_a, double yaw_b) {
  double d = std::fmod(std::fabs(yaw_a - yaw_b) * 180.0 / M_PI, 360.0);
  if (d > 180.0) d = 360.0 - d;
  return d;
}

double yawOfQuaternion(const std::array<double, 4>& q) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!std::isfinite(norm) || norm < 1e-9) {
    fail("rotation [{}, {}, {}, {}] is not a valid quaternion", q[0], q[1], q[2], q[3]);
  }
  // Where the rotation sends -Z (the agent's forward), projected on the floor:
  // tolerates slightly tilted rotations written by other tools.
  const double x = q[0] / norm, y = q[1] / norm, z = q[2] / norm, w = q[3] / norm;
  const double fx = -(2.0 * (x * z + w * y));
  const double fz = -(1.0 - 2.0 * (x * x + y * y));
  return std::atan2(-fx, -fz);
}

std::array<double, 4> quaternionOfYaw(double yaw) {
  return {0.0, std::sin(yaw * 0.5), 0.0, std::cos(yaw * 0.5)};
}

sim::Pose StoredPose::toPose() const {
  sim::Pose pose;
  pose.position = Eigen::Vector3f(static_cast<float>(position[0]), static_cast<float>(position[1]),
                                  static_cast<float>(position[2]));
  pose.yaw = static_cast<float>(yawOfQuaternion(rotation));
  return pose;
}

StoredPose StoredPose::fromPose(const sim::Pose& pose) {
  StoredPose s;
  s.position = {pose.position.x(), pose.position.y(), pose.position.z()};
  s.rotation = quaternionOfYaw(pose.yaw);
  return s;
}

double Episode::euclideanDistance() const {
  const double dx = start.position[0] - goal.position[0];
  const double dy = start.position[1] - goal.position[1];
  const double dz = start.position[2] - goal.position[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double Episode::headingDifferenceDeg() const {
  return episodes::headingDifferenceDeg(yawOfQuaternion(start.rotation), yawOfQuaternion(goal.rotation));
}

bool Episode::operator==(const Episode& o) const {
  return scene_id == o.scene_id && episode_id == o.episode_id && start == o.start &&
         goal == o.goal && length_shortest == o.length_shortest && path_type == o.path_type &&
         difficulty == o.difficulty && easy_start == o.easy_start;
}

}  // namespace navbench::episodes
