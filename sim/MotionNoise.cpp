#include "sim/MotionNoise.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::sim {

namespace {

void requireStd(float v, const char* where, const char* field) {
  if (!std::isfinite(v) || v < 0.0f) fail("{}: {} must be a finite number >= 0, got {}", where, field, v);
}

/// The rotation about +Y that takes the agent's (forward, right) frame at
/// `yaw` to the world's floor axes: forward is (-sin, -cos), right (cos, -sin)
/// in (x, z), per Pose's conventions.
Eigen::Vector3f toWorld(float yaw, float forward, float right) {
  const float s = std::sin(yaw), c = std::cos(yaw);
  return Eigen::Vector3f(-s * forward + c * right, 0.0f, -c * forward - s * right);
}

}  // namespace

bool ActuationNoise::active() const {
  return forward_mean_m != 0.0f || forward_std_m > 0.0f || lateral_mean_m != 0.0f || lateral_std_m > 0.0f ||
         forward_yaw_mean_deg != 0.0f || forward_yaw_std_deg > 0.0f || turn_mean_deg != 0.0f || turn_std_deg > 0.0f ||
         turn_translation_std_m > 0.0f;
}

bool ActuationNoise::operator==(const ActuationNoise& o) const {
  return forward_mean_m == o.forward_mean_m && forward_std_m == o.forward_std_m && lateral_mean_m == o.lateral_mean_m &&
         lateral_std_m == o.lateral_std_m && forward_yaw_mean_deg == o.forward_yaw_mean_deg &&
         forward_yaw_std_deg == o.forward_yaw_std_deg && turn_mean_deg == o.turn_mean_deg &&
         turn_std_deg == o.turn_std_deg && turn_translation_std_m == o.turn_translation_std_m;
}

float truncatedGaussian(SeededRng& rng, float mean, float std) {
  if (!(std > 0.0f)) return mean;
  double z = rng.normal();
  while (std::abs(z) > 3.0) z = rng.normal();  // 0.27% of draws are redrawn
  return mean + static_cast<float>(z) * std;
}

bool PoseNoise::active() const { return position_std_m > 0.0f || yaw_std_deg > 0.0f; }

bool PoseNoise::operator==(const PoseNoise& o) const {
  return position_std_m == o.position_std_m && yaw_std_deg == o.yaw_std_deg && accumulate == o.accumulate;
}

void validate(const ActuationNoise& n, const char* where) {
  for (const auto& [v, field] : {std::pair{n.forward_mean_m, "forward_mean_m"}, {n.lateral_mean_m, "lateral_mean_m"},
                                 {n.forward_yaw_mean_deg, "forward_yaw_mean_deg"}, {n.turn_mean_deg, "turn_mean_deg"}})
    if (!std::isfinite(v)) fail("{}: {} must be finite, got {}", where, field, v);
  requireStd(n.forward_std_m, where, "forward_std_m");
  requireStd(n.lateral_std_m, where, "lateral_std_m");
  requireStd(n.forward_yaw_std_deg, where, "forward_yaw_std_deg");
  requireStd(n.turn_std_deg, where, "turn_std_deg");
  requireStd(n.turn_translation_std_m, where, "turn_translation_std_m");
}

void validate(const PoseNoise& n, const char* where) {
  requireStd(n.position_std_m, where, "position_std_m");
  requireStd(n.yaw_std_deg, where, "yaw_std_deg");
}

void PoseOdometry::reset(const PoseNoise& noise, const Pose& start, uint64_t seed) {
  noise_ = noise;
  truth_ = start;
  estimate_ = start;
  rng_ = SeededRng(seed);
}

void PoseOdometry::advance(const Pose& now) {
  if (!noise_.active()) {
    truth_ = now;
    estimate_ = now;
    return;
  }
  // The true motion in the previous true frame...
  const Eigen::Vector3f d = now.position - truth_.position;
  const float s = std::sin(truth_.yaw), c = std::cos(truth_.yaw);
  float forward = -s * d.x() - c * d.z();
  float right = c * d.x() - s * d.z();
  float turn = wrapAngle(now.yaw - truth_.yaw);
  // ... as the sensor reads it ...
  forward += static_cast<float>(rng_.normal()) * noise_.position_std_m;
  right += static_cast<float>(rng_.normal()) * noise_.position_std_m;
  turn += degToRad(static_cast<float>(rng_.normal()) * noise_.yaw_std_deg);
  // ... composed onto the estimate (drift) or onto the last true pose.
  const Pose base = noise_.accumulate ? estimate_ : truth_;
  estimate_.position = base.position + toWorld(base.yaw, forward, right);
  estimate_.position.y() = base.position.y() + d.y();  // heights are read exactly: floors are flat here
  estimate_.yaw = wrapAngle(base.yaw + turn);
  truth_ = now;
}

}  // namespace navbench::sim
