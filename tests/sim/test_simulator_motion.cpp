// Simulator motion (no rendering): actions move and turn the agent the way
// Habitat's agent does, on scenes with exactly known geometry.
#include "sim/CollisionWorld.h"
#include "core/Error.h"
#include "sim/Simulator.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

using namespace navbench;
using sim::Action;
using V = Eigen::Vector3f;
namespace fx = navbench::testing;

namespace {

constexpr float kStep = 0.25f;
constexpr float kTurn = sim::kPi / 12;  // 15 degrees

std::unique_ptr<sim::Simulator> motionSim(sim::Scene scene) { return fx::motionSimulator(std::move(scene)); }
sim::Pose pose(float x, float z, float yaw) { return fx::floorPose(x, z, yaw); }

}  // namespace

TEST(SimulatorMotion, TurningDoesNotMove) {
  auto sim = motionSim(fx::boxRoom(-2, -2, 2, 2));
  sim->reset(pose(0.3f, -0.4f, 0.0f));
  for (int i = 1; i <= 24; ++i) {
    const auto& obs = sim->step(Action::TurnLeft);
    EXPECT_EQ(obs.pose.position, V(0.3f, 0, -0.4f));
    EXPECT_FALSE(obs.collided);
    EXPECT_FLOAT_EQ(obs.moved, 0.0f);
    EXPECT_NEAR(std::remainder(obs.pose.yaw - i * kTurn, 2 * sim::kPi), 0.0f, 1e-4f) << i;
  }
  for (int i = 1; i <= 5; ++i) {
    const auto& obs = sim->step(Action::TurnRight);
    EXPECT_EQ(obs.pose.position, V(0.3f, 0, -0.4f));
    EXPECT_NEAR(std::remainder(obs.pose.yaw + i * kTurn, 2 * sim::kPi), 0.0f, 1e-4f) << i;
  }
}

TEST(SimulatorMotion, ForwardFollowsTheHeading) {
  auto sim = motionSim(fx::boxRoom(-2, -2, 2, 2));
  sim->reset(pose(0, 0, 0.0f));
  // Yaw 0 looks along -Z.
  const auto& a = sim->step(Action::MoveForward);
  EXPECT_NEAR(a.pose.position.x(), 0.0f, 1e-6f);
  EXPECT_NEAR(a.pose.position.z(), -kStep, 1e-6f);
  EXPECT_NEAR(a.moved, kStep, 1e-6f);
  EXPECT_FALSE(a.collided);
  // Six left turns (90 degrees counter-clockwise from above) look along -X.
  for (int i = 0; i < 6; ++i) sim->step(Action::TurnLeft);
  const auto& b = sim->step(Action::MoveForward);
  EXPECT_NEAR(b.pose.position.x(), -kStep, 1e-5f);
  EXPECT_NEAR(b.pose.position.z(), -kStep, 1e-5f);
  EXPECT_NEAR(b.moved, kStep, 1e-5f);
  // Rendering is off: no images.
  EXPECT_TRUE(b.rgb.empty());
  EXPECT_TRUE(b.depth.empty());
}

TEST(SimulatorMotion, StopChangesNothing) {
  auto sim = motionSim(fx::boxRoom(-2, -2, 2, 2));
  sim->reset(pose(0.5f, 0.5f, 1.0f));
  const auto& obs = sim->step(Action::Stop);
  EXPECT_EQ(obs.pose.position, V(0.5f, 0, 0.5f));
  EXPECT_FLOAT_EQ(obs.pose.yaw, 1.0f);
  EXPECT_FALSE(obs.collided);
}

TEST(SimulatorMotion, WalkingIntoAWallCollidesAndStops) {
  auto sim = motionSim(fx::boxRoom(-2, -2, 2, 2));
  sim->reset(pose(0, 0, 0.0f));  // facing the north wall at z = -2
  int collided = 0;
  for (int i = 0; i < 20; ++i) {
    const auto& obs = sim->step(Action::MoveForward);
    collided += obs.collided;
    ASSERT_GE(obs.pose.position.z() + 2.0f, 0.1f - 1e-4f) << "step " << i;
    ASSERT_TRUE(sim->collision().isFree(obs.pose.position));
  }
  EXPECT_GE(collided, 12);
  // The last steps were blocked: no motion at all.
  const auto& last = sim->step(Action::MoveForward);
  EXPECT_TRUE(last.collided);
  EXPECT_LT(last.moved, 1e-3f);
  EXPECT_LT(last.pose.position.z() + 2.0f, 0.1f + 0.01f);  // it did reach the wall
}

TEST(SimulatorMotion, PassesAnEightyCentimetreDoorway) {
  auto sim = motionSim(fx::twoRoomsWithDoor(0.8f));
  sim->reset(pose(-2.0f, 0.0f, -sim::kPi / 2));  // facing +X, through the door centre
  for (int i = 0; i < 16; ++i) {
    const auto& obs = sim->step(Action::MoveForward);
    EXPECT_FALSE(obs.collided) << "step " << i;
  }
  EXPECT_NEAR(sim->pose().position.x(), 2.0f, 1e-3f);
  EXPECT_NEAR(sim->pose().position.z(), 0.0f, 1e-3f);
}

TEST(SimulatorMotion, NonFinitePoseIsRejected) {
  auto sim = motionSim(fx::boxRoom(-2, -2, 2, 2));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(sim->reset(pose(nan, 0, 0)), navbench::Error);
  EXPECT_THROW(sim->reset(pose(0, 0, nan)), navbench::Error);
  EXPECT_THROW(sim->reset(pose(0, std::numeric_limits<float>::infinity(), 0)), navbench::Error);
  try {
    sim->reset(pose(nan, 0, 0));
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("reset"), std::string::npos) << e.what();
  }
}
