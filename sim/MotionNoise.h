#pragma once
// The simulator's motion and sensing models beyond the ideal agent: Gaussian
// actuation noise on every commanded action, and noisy odometry for agents
// that read pose. Both are off by default (NRNS's "w/out noise") and seeded
// per episode by the evaluator, so a run's records do not depend on threads,
// batches, ranks or resumes. Sliding along walls is SimulatorConfig::sliding.
#include "sim/Pose.h"

#include "core/SeededRng.h"

#include <cstdint>
#include <vector>

namespace navbench::sim {

/// Perturbation of each commanded action, in the agent's frame at the start
/// of the action, as Habitat-Sim's PyRobotNoisyActuation applies it: every
/// term is a Gaussian truncated at 3 standard deviations around its mean, and
/// a turn's terms act in the turn's direction (a right turn overshoots as a
/// left one does). Collision is resolved after it: the perturbed move is what
/// the body attempts.
struct ActuationNoise {
  // MOVE_FORWARD: forward_step + N(forward_mean_m, forward_std_m) ahead,
  // N(lateral_mean_m, lateral_std_m) to the right, then the heading turns by
  // N(forward_yaw_mean_deg, forward_yaw_std_deg) (positive: left).
  float forward_mean_m = 0.0f;
  float forward_std_m = 0.0f;
  float lateral_mean_m = 0.0f;
  float lateral_std_m = 0.0f;
  float forward_yaw_mean_deg = 0.0f;
  float forward_yaw_std_deg = 0.0f;
  // TURN_LEFT / TURN_RIGHT: turn_deg + N(turn_mean_deg, turn_std_deg), and
  // the feet shift by N(0, turn_translation_std_m) ahead and to the right.
  float turn_mean_deg = 0.0f;
  float turn_std_deg = 0.0f;
  float turn_translation_std_m = 0.0f;

  /// False when every term is zero: the simulator then draws nothing and
  /// moves exactly as the ideal agent.
  bool active() const;
  bool operator==(const ActuationNoise& o) const;
};

/// One float field of a noise model, by the name config files give it.
template <typename Model>
struct NoiseField {
  const char* name;
  float Model::*member;
  bool spread;  ///< a standard deviation (>= 0), else a mean (any finite value)
};
/// Every field of ActuationNoise, in the order config files list them.
const std::vector<NoiseField<ActuationNoise>>& actuationFields();

/// A draw of N(mean, std) truncated at mean +- 3 std (rejection, so the same
/// seed gives the same draws everywhere); `mean` without a draw when std is 0.
float truncatedGaussian(SeededRng& rng, float mean, float std);

/// Noisy odometry: the pose an agent that uses pose reads. Each step the true
/// motion since the last step (forward, right, yaw, in the agent's frame) gets
/// N(0, position_std_m) on both floor axes and N(0, yaw_std_deg), and is then
/// composed onto the previous estimate (accumulate: drift grows, as wheel
/// odometry's does) or onto the previous true pose (NRNS's sensor: the error
/// never exceeds one step's).
struct PoseNoise {
  float position_std_m = 0.0f;
  float yaw_std_deg = 0.0f;
  bool accumulate = true;

  bool active() const;
  bool operator==(const PoseNoise& o) const;
};
/// PoseNoise's float fields (`accumulate` apart), in config order.
const std::vector<NoiseField<PoseNoise>>& poseFields();

/// Throws navbench::Error naming `where` and the field when a term is
/// negative or not finite.
void validate(const ActuationNoise& noise, const char* where);
void validate(const PoseNoise& noise, const char* where);

/// The odometry an agent reads under PoseNoise. Without noise the estimate is
/// the true pose, bit for bit.
class PoseOdometry {
 public:
  /// Starts an episode at the true pose `start` with the episode's seed.
  void reset(const PoseNoise& noise, const Pose& start, uint64_t seed);
  /// The agent has moved (or not) to the true pose `now`: one sensor reading.
  void advance(const Pose& now);
  const Pose& estimate() const { return estimate_; }

 private:
  PoseNoise noise_;
  Pose truth_;
  Pose estimate_;
  SeededRng rng_{0};
};

}  // namespace navbench::sim
