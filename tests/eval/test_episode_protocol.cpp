// EpisodeProtocol's failure accounting on a hand-built episode in an empty
// room: the distances follow from 0.25 m steps along a straight line, the
// facing from 15 degree turns against the goal's heading.
#include "eval/EpisodeProtocol.h"

#include "sim/CollisionWorld.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <memory>

using namespace navbench;

namespace {

struct Room {
  std::shared_ptr<const sim::Scene> scene = std::make_shared<const sim::Scene>(navbench::testing::boxRoom(-3, -3, 3, 3));
  std::shared_ptr<const sim::CollisionWorld> world = std::make_shared<const sim::CollisionWorld>(*scene);
  sim::Simulator sim{scene, world, [] {
                       sim::SimulatorConfig c;
                       c.render = false;  // geometry only
                       return c;
                     }()};
};

/// Start at z = 1.5 facing -z (yaw 0); the goal 1.95 m ahead at z = -0.45 with heading `goal_yaw`.
episodes::Episode straightAhead(float goal_yaw) {
  episodes::Episode e;
  e.scene_id = "box";
  e.episode_id = "0";
  sim::Pose start, goal;
  start.position = Eigen::Vector3f(0, 0, 1.5f);
  goal.position = Eigen::Vector3f(0, 0, -0.45f);
  goal.yaw = goal_yaw;
  e.start = episodes::StoredPose::fromPose(start);
  e.goal = episodes::StoredPose::fromPose(goal);
  e.length_shortest = 1.95;
  return e;
}

void repeat(eval::EpisodeProtocol& run, sim::Action a, int n) {
  for (int i = 0; i < n; ++i) ASSERT_FALSE(run.step(a));
}

}  // namespace

TEST(EpisodeProtocol, FailureAccountingFollowsTheWalk) {
  Room room;
  eval::EpisodeProtocol run;
  run.start(room.sim, straightAhead(0.0f), 100);
  EXPECT_NEAR(run.minDistanceToGoal(), 1.95, 1e-5);  // the start counts
  EXPECT_EQ(run.firstStepWithinSuccess(), -1);
  repeat(run, sim::Action::MoveForward, 3);  // 1.2 m away: not yet
  EXPECT_EQ(run.firstStepWithinSuccess(), -1);
  repeat(run, sim::Action::MoveForward, 1);  // 0.95 m, facing the goal's heading
  EXPECT_EQ(run.firstStepWithinSuccess(), 4);
  EXPECT_TRUE(run.goalInViewWithinSuccess());
  repeat(run, sim::Action::MoveForward, 6);  // past it: 0.05 m at step 8, then 0.55 m
  EXPECT_NEAR(run.minDistanceToGoal(), 0.05, 1e-4);
  EXPECT_NEAR(run.distanceToGoal(), 0.55, 1e-4);
  EXPECT_EQ(run.firstStepWithinSuccess(), 4);
}

TEST(EpisodeProtocol, WithinTheRadiusFacingAwayIsNotTheGoalInView) {
  Room room;
  eval::EpisodeProtocol run;
  run.start(room.sim, straightAhead(static_cast<float>(M_PI)), 100);  // the goal view looks back at the start
  repeat(run, sim::Action::MoveForward, 4);
  EXPECT_EQ(run.firstStepWithinSuccess(), 4);
  EXPECT_FALSE(run.goalInViewWithinSuccess());  // 180 degrees off
  repeat(run, sim::Action::TurnLeft, 8);         // 120 degrees turned: 60 off
  EXPECT_FALSE(run.goalInViewWithinSuccess());
  repeat(run, sim::Action::TurnLeft, 2);         // 150 degrees: 30 off, within 45
  EXPECT_TRUE(run.goalInViewWithinSuccess());
  // Facing the goal's heading beyond the radius does not count.
  eval::EpisodeProtocol far;
  far.start(room.sim, straightAhead(0.0f), 100);
  repeat(far, sim::Action::MoveForward, 3);
  EXPECT_FALSE(far.goalInViewWithinSuccess());
}
