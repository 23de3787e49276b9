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

const std::vector<NoiseField<ActuationNoise>>& actuationFields() {
  using A = ActuationNoise;
  static const std::vector<NoiseField<A>> fields = {
      {"forward_mean_m", &A::forward_mean_m, false},           {"forward_std_m", &A::forward_std_m, true},
      {"lateral_mean_m", &A::lateral_mean_m, false},           {"lateral_std_m", &A::lateral_std_m, true},
      {"forward_yaw_mean_deg", &A::forward_yaw_mean_deg, false}, {"forward_yaw_std_deg", &A::forward_yaw_std_deg, true},
      {"turn_mean_deg", &A::turn_mean_deg, false},             {"turn_std_deg", &A::turn_std_deg, true},
      {"turn_translation_std_m", &A::turn_translation_std_m, true}};
  return fields;
}

const std::vector<NoiseField<PoseNoise>>& poseFields() {
  static const std::vector<NoiseField<PoseNoise>> fields = {{"position_std_m", &PoseNoise::position_std_m, true},
                                                            {"yaw_std_deg", &PoseNoise::yaw_std_deg, true}};
  return fields;
}

namespace {

template <typename Model>
bool anyActive(const Model& m, const std::vector<NoiseField<Model>>& fields) {
  for (const auto& f : fields)
    if (f.spread ? m.*f.member > 0.0f : m.*f.member != 0.0f) return true;
  return false;
}

template <typename Model>
bool sameFields(const Model& a, const Model& b, const std::vector<NoiseField<Model>>& fields) {
  for (const auto& f : fields)
    if (a.*f.member != b.*f.member) return false;
  return true;
}

template <typename Model>
void validateFields(const Model& m, const std::vector<NoiseField<Model>>& fields, const char* where) {
  for (const auto& f : fields) {
    const float v = m.*f.member;
    if (f.spread) {
      requireStd(v, where, f.name);
    } else if (!std::isfinite(v)) {
      fail("{}: {} must be finite, got {}", where, f.name, v);
    }
  }
}

}  // namespace

bool ActuationNoise::active() const { return anyActive(*this, actuationFields()); }
bool ActuationNoise::operator==(const ActuationNoise& o) const { return sameFields(*this, o, actuationFields()); }

float truncatedGaussian(SeededRng& rng, float mean, float std) {
  if (!(std > 0.0f)) return mean;
  double z = rng.normal();
  while (std::abs(z) > 3.0) z = rng.normal();  // 0.27% of draws are redrawn
  return mean + static_cast<float>(z) * std;
}

bool PoseNoise::active() const { return anyActive(*this, poseFields()); }
bool PoseNoise::operator==(const PoseNoise& o) const { return sameFields(*this, o, poseFields()) && accumulate == o.accumulate; }

void validate(const ActuationNoise& n, const char* where) { validateFields(n, actuationFields(), where); }
void validate(const PoseNoise& n, const char* where) { validateFields(n, poseFields(), where); }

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
