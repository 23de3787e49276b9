// The simulator's motion models: actuation noise whose statistics match the
// configured ones (tolerances from the sample size), zero noise identical to
// the ideal agent, sliding off stopping at a wall at a known distance, and the
// pose sensor's odometry with and without accumulating drift.
#include "sim/CollisionWorld.h"
#include "sim/MotionNoise.h"
#include "sim/Simulator.h"
#include "core/Error.h"
#include "core/SeededRng.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

using namespace navbench;
using sim::Action;
using V = Eigen::Vector3f;
namespace fx = navbench::testing;

namespace {

constexpr float kStep = 0.25f;
constexpr float kRadius = 0.1f;
// A N(0, 1) truncated at +-3 has standard deviation sqrt(1 - 6 phi(3) / (2 Phi(3) - 1)).
const double kTruncatedStd = std::sqrt(1.0 - 6.0 * 0.0044318484 / 0.9973002039);

std::unique_ptr<sim::Simulator> motionSim(sim::Scene scene, const sim::SimulatorConfig& config = {}) {
  return fx::motionSimulator(std::move(scene), config);
}
sim::Pose pose(float x, float z, float yaw) { return fx::floorPose(x, z, yaw); }

/// Mean and standard deviation of a sample.
struct Moments {
  double mean = 0, std = 0;
};
Moments moments(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (double x : v) m.std += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(m.std / static_cast<double>(v.size() - 1));
  return m;
}

/// A sample of N(mean, std) truncated at 3 std has this mean and spread, to
/// within 5 standard errors (of the mean: s / sqrt(n); of the spread: s /
/// sqrt(2n)).
void expectTruncatedGaussian(const std::vector<double>& sample, double mean, double std, const char* what) {
  const Moments m = moments(sample);
  const double n = static_cast<double>(sample.size());
  const double s = std * kTruncatedStd;
  EXPECT_NEAR(m.mean, mean, 5.0 * s / std::sqrt(n)) << what;
  EXPECT_NEAR(m.std, s, 5.0 * s / std::sqrt(2.0 * n)) << what;
}

sim::ActuationNoise habitatLocobot() {
  sim::ActuationNoise n;  // configs/sim/locobot-habitat.yaml
  n.forward_mean_m = 0.014f;
  n.forward_std_m = 0.0775f;
  n.lateral_mean_m = 0.009f;
  n.lateral_std_m = 0.0707f;
  n.forward_yaw_mean_deg = 0.458f;
  n.forward_yaw_std_deg = 3.62f;
  n.turn_mean_deg = 1.318f;
  n.turn_std_deg = 6.27f;
  n.turn_translation_std_m = 0.05f;
  return n;
}

}  // namespace

TEST(ActuationNoise, ForwardAndTurnStatisticsMatchTheConfiguredOnes) {
  sim::SimulatorConfig config;
  config.actuation = habitatLocobot();
  const sim::ActuationNoise& n = config.actuation;
  auto sim = motionSim(fx::boxRoom(-5, -5, 5, 5), config);
  sim->seedNoise(7);
  const int samples = 3000;
  std::vector<double> ahead, aside, yaw, turnL, turnR, shiftAhead, shiftAside;
  for (int i = 0; i < samples; ++i) {
    // Each draw from the centre of the room, facing a different way: no wall
    // is within reach, so the body goes exactly where the noise sends it.
    const sim::Pose start = pose(0, 0, 0.37f * static_cast<float>(i));
    const V f = start.forward(), right(-f.z(), 0, f.x());
    sim->reset(start);
    const auto& a = sim->step(Action::MoveForward);
    ASSERT_FALSE(a.collided);
    const V d = a.pose.position - start.position;
    ahead.push_back(d.dot(f) - kStep);
    aside.push_back(d.dot(right));
    yaw.push_back(sim::radToDeg(sim::wrapAngle(a.pose.yaw - start.yaw)));
    sim->reset(start);
    const auto& l = sim->step(Action::TurnLeft);
    turnL.push_back(sim::radToDeg(sim::wrapAngle(l.pose.yaw - start.yaw)) - 15.0);
    const V s = l.pose.position - start.position;
    shiftAhead.push_back(s.dot(f));
    shiftAside.push_back(s.dot(right));
    sim->reset(start);
    // A right turn overshoots to the right as a left turn does to the left.
    turnR.push_back(-sim::radToDeg(sim::wrapAngle(sim->step(Action::TurnRight).pose.yaw - start.yaw)) - 15.0);
  }
  expectTruncatedGaussian(ahead, n.forward_mean_m, n.forward_std_m, "forward");
  expectTruncatedGaussian(aside, n.lateral_mean_m, n.lateral_std_m, "lateral");
  expectTruncatedGaussian(yaw, n.forward_yaw_mean_deg, n.forward_yaw_std_deg, "heading on a forward move");
  expectTruncatedGaussian(turnL, n.turn_mean_deg, n.turn_std_deg, "left turn");
  expectTruncatedGaussian(turnR, n.turn_mean_deg, n.turn_std_deg, "right turn");
  expectTruncatedGaussian(shiftAhead, 0.0, n.turn_translation_std_m, "a turn's shift ahead");
  expectTruncatedGaussian(shiftAside, 0.0, n.turn_translation_std_m, "a turn's shift aside");
  // Truncated at 3 standard deviations: no draw beyond.
  for (double x : ahead) ASSERT_LE(std::abs(x - n.forward_mean_m), 3.0 * n.forward_std_m + 1e-4);
}

TEST(ActuationNoise, ZeroNoiseMovesExactlyAsTheIdealAgent) {
  // The ideal agent's motion, written out: a swept move of forward_step along
  // the heading, and turns of exactly turn_deg.
  sim::Scene scene = fx::boxRoom(-2, -2, 2, 2);
  auto shared = fx::share(std::move(scene));
  auto world = std::make_shared<const sim::CollisionWorld>(*shared);
  sim::SimulatorConfig config;
  config.render = false;
  sim::Simulator noisefree(shared, world, config);
  noisefree.seedNoise(99);  // no noise: the seed changes nothing
  sim::Pose ideal = noisefree.reset(pose(0.3f, 0.2f, 0.4f)).pose;
  SeededRng rng(5);
  int collisions = 0;
  for (int i = 0; i < 400; ++i) {
    const Action a = static_cast<Action>(rng.range(0, 2));
    const sim::Observation& o = noisefree.step(a);
    if (a == Action::MoveForward) {
      const sim::MoveResult r = world->move(ideal.position, ideal.forward() * config.forward_step);
      ideal.position = r.position;
      collisions += r.collided ? 1 : 0;
    } else {
      const float turn = sim::degToRad(config.turn_deg);
      ideal.yaw = sim::wrapAngle(a == Action::TurnLeft ? ideal.yaw + turn : ideal.yaw - turn);
    }
    ASSERT_EQ(o.pose.position, ideal.position) << "step " << i;  // bit for bit
    ASSERT_EQ(o.pose.yaw, ideal.yaw) << "step " << i;
  }
  EXPECT_GT(collisions, 10);  // the walk met the walls, where sliding acts
}

TEST(ActuationNoise, TheSameSeedGivesTheSameWalk) {
  sim::SimulatorConfig config;
  config.actuation = habitatLocobot();
  auto a = motionSim(fx::boxRoom(-2, -2, 2, 2), config);
  auto b = motionSim(fx::boxRoom(-2, -2, 2, 2), config);
  auto walk = [](sim::Simulator& s, uint64_t seed) {
    s.seedNoise(seed);
    s.reset(pose(0, 0, 0));
    std::vector<sim::Pose> poses;
    for (int i = 0; i < 60; ++i) poses.push_back(s.step(i % 3 == 2 ? Action::TurnLeft : Action::MoveForward).pose);
    return poses;
  };
  const auto first = walk(*a, 11), again = walk(*b, 11), other = walk(*b, 12);
  for (size_t i = 0; i < first.size(); ++i) {
    ASSERT_EQ(first[i].position, again[i].position) << i;
    ASSERT_EQ(first[i].yaw, again[i].yaw) << i;
  }
  EXPECT_NE(first.back().position, other.back().position);
}

TEST(Sliding, OffStopsAtTheWallAtAKnownDistance) {
  // The north wall's inner face is z = -2. From 0.2 m before the body
  // touches it, a 0.25 m step at 45 degrees towards it reaches the contact
  // after 0.2 / cos45 = 0.283 m: the whole step is 0.25 m, so a first step
  // is free; the second meets the wall 0.033 m on.
  const float c45 = std::cos(sim::kPi / 4);
  for (bool sliding : {true, false}) {
    sim::SimulatorConfig config;
    config.sliding = sliding;
    auto sim = motionSim(fx::boxRoom(-2, -2, 2, 2), config);
    const float gap = 0.2f;  // between the body and the wall
    const V start(0.0f, 0.0f, -2.0f + kRadius + gap);
    sim->reset(pose(start.x(), start.z(), -sim::kPi / 4));  // yaw -45 degrees: towards +x and -z
    const auto& first = sim->step(Action::MoveForward);
    EXPECT_FALSE(first.collided);
    EXPECT_NEAR(first.moved, kStep, 1e-5f);
    const auto& second = sim->step(Action::MoveForward);
    EXPECT_TRUE(second.collided);
    const V end = second.pose.position;
    EXPECT_NEAR(end.z(), -2.0f + kRadius, 0.01f) << "at the wall, not in it";
    EXPECT_GE(end.z(), -2.0f + kRadius - 1e-4f);
    // 0.033 m left to the contact; the sweep stops Bullet's margin and its
    // backoff (about 1 cm along the step here) short of it.
    const float toContact = gap / c45 - kStep;
    if (sliding) {
      // The rest of the step slides along the wall: x gains the step's x part.
      EXPECT_NEAR(end.x() - start.x(), 2 * kStep * c45, 0.01f);
    } else {
      // Stopped where the body touched: x gained only up to the contact.
      EXPECT_NEAR(second.moved, toContact, 0.015f);
      EXPECT_LT(second.moved, toContact);
      EXPECT_NEAR(end.x() - start.x(), (kStep + toContact) * c45, 0.015f);
      // And a further step into the wall goes nowhere.
      const auto& third = sim->step(Action::MoveForward);
      EXPECT_TRUE(third.collided);
      EXPECT_LT(third.moved, 0.01f);
    }
  }
}

TEST(PoseOdometry, WithoutNoiseItIsTheTruePose) {
  sim::PoseOdometry odometry;
  sim::Pose truth = pose(1, 2, 0.5f);
  odometry.reset({}, truth, 3);
  for (int i = 0; i < 20; ++i) {
    truth.position += truth.forward() * kStep;
    truth.yaw = sim::wrapAngle(truth.yaw + 0.26f);
    odometry.advance(truth);
    ASSERT_EQ(odometry.estimate().position, truth.position);
    ASSERT_EQ(odometry.estimate().yaw, truth.yaw);
  }
}

TEST(PoseOdometry, DriftGrowsAsTheSquareRootOfStepsOnlyWhenItAccumulates) {
  // Walking straight along -z for N steps, each reading adds N(0, s) to the
  // sideways motion (or N(0, y) to the turn). Accumulated, the error after N
  // steps is a sum of N draws (spread s sqrt(N)); NRNS's sensor restarts from
  // the true pose each step (spread s). Position and heading noise are
  // checked apart: a heading error would also turn later steps sideways.
  const float s = 0.01f, yawDeg = 0.5f;
  const int steps = 25, episodes = 600;
  for (bool accumulate : {true, false}) {
    for (bool heading : {false, true}) {
      sim::PoseNoise noise;
      (heading ? noise.yaw_std_deg : noise.position_std_m) = heading ? yawDeg : s;
      noise.accumulate = accumulate;
      std::vector<double> err;
      for (int e = 0; e < episodes; ++e) {
        sim::PoseOdometry odometry;
        sim::Pose truth = pose(0, 0, 0);
        odometry.reset(noise, truth, static_cast<uint64_t>(e));
        for (int i = 0; i < steps; ++i) {
          truth.position.z() -= kStep;
          odometry.advance(truth);
        }
        const sim::Pose& est = odometry.estimate();
        err.push_back(heading ? sim::radToDeg(sim::wrapAngle(est.yaw - truth.yaw)) : est.position.x() - truth.position.x());
      }
      const double one = heading ? yawDeg : s;
      const double spread = accumulate ? one * std::sqrt(double(steps)) : one;
      const Moments m = moments(err);
      EXPECT_NEAR(m.mean, 0.0, 5.0 * spread / std::sqrt(double(episodes))) << accumulate << heading;
      EXPECT_NEAR(m.std, spread, 5.0 * spread / std::sqrt(2.0 * episodes)) << accumulate << heading;
    }
  }
}

TEST(MotionNoise, NegativeOrNonFiniteSpreadsAreNamedErrors) {
  sim::ActuationNoise a;
  a.turn_std_deg = -1.0f;
  try {
    sim::validate(a, "cfg.yaml");
    FAIL() << "negative spread accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml: turn_std_deg"), std::string::npos) << e.what();
  }
  sim::PoseNoise p;
  p.position_std_m = std::nanf("");
  EXPECT_THROW(sim::validate(p, "cfg.yaml"), Error);
  a = {};
  a.forward_mean_m = INFINITY;
  EXPECT_THROW(sim::validate(a, "cfg.yaml"), Error);
}
