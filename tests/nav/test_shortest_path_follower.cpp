// The shortest-path follower: exact action sequences where the answer is
// known, doorways, unreachable goals, obstacles the map does not know about,
// and reaching the goal from every start of the quick preset.
#include "episodes/Dataset.h"
#include "episodes/EpisodeGenerator.h"
#include "nav/ShortestPathFollower.h"
#include "scenes/HomeGenerator.h"
#include "scenes/SceneSet.h"
#include "sim/Simulator.h"
#include "episodes/EpisodeTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace navbench;
using namespace navbench::episodes;
using namespace navbench::nav;

namespace {

struct FollowerRun {
  std::vector<sim::Action> actions;   // every action, the final STOP included
  std::vector<sim::Pose> poses;       // pose before each action, then the final one
  FollowerStatus status = FollowerStatus::Moving;
  double walked = 0.0;
  int collisions = 0;
  int plans = 0;
};

FollowerRun drive(const GeneratorScene& scene, const sim::Pose& start, const Eigen::Vector3f& goal,
          float goal_radius = 0.05f, int max_steps = 500) {
  sim::SimulatorConfig config;
  config.render = false;
  sim::Simulator sim(scene.scene, scene.collision, config);
  ShortestPathFollower follower(*scene.geodesic, config.forward_step, config.turn_deg, goal_radius);
  FollowerRun run;
  sim.reset(start);
  for (int i = 0; i <= max_steps; ++i) {
    run.poses.push_back(sim.pose());
    const sim::Action a = follower.nextAction(sim.pose(), goal);
    run.actions.push_back(a);
    if (a == sim::Action::Stop) break;
    const sim::Observation& obs = sim.step(a);
    run.walked += obs.moved;
    run.collisions += obs.collided ? 1 : 0;
  }
  run.status = follower.status();
  run.plans = follower.plans();
  return run;
}

float horizontal(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

}  // namespace

TEST(ShortestPathFollower, TurnsToFaceThePathThenWalksIt) {
  const auto scene = navbench::testing::prepareScene("box.glb", navbench::testing::boxRoom(-2, -5, 2, 1));
  sim::Pose start;
  start.position = Eigen::Vector3f(0, 0, 0);
  start.yaw = sim::kPi;  // facing +Z, the goal is 4 m along -Z
  const FollowerRun run = drive(scene, start, Eigen::Vector3f(0, 0, -4));
  // 180 degrees = 12 turns of 15, then 16 steps of 0.25 m, then STOP.
  ASSERT_EQ(run.actions.size(), 29u);
  // Exactly behind: either side is shortest; it must keep to the one it picked.
  EXPECT_TRUE(run.actions[0] == sim::Action::TurnLeft || run.actions[0] == sim::Action::TurnRight);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(run.actions[i], run.actions[0]) << i;
  for (int i = 12; i < 28; ++i) EXPECT_EQ(run.actions[i], sim::Action::MoveForward) << i;
  EXPECT_EQ(run.actions[28], sim::Action::Stop);
  EXPECT_EQ(run.status, FollowerStatus::Arrived);
  EXPECT_NEAR(run.poses.back().position.z(), -4.0f, 1e-3f);
  EXPECT_NEAR(run.walked, 4.0, 1e-3);
  EXPECT_EQ(run.collisions, 0);
  EXPECT_EQ(run.plans, 1);  // one plan, followed to the end

  // A goal 20 degrees to the right: one right turn (15, error 5 < 7.5), walk.
  const float yaw = sim::degToRad(-20.0f);
  const Eigen::Vector3f goal(-3.0f * std::sin(yaw), 0.0f, -3.0f * std::cos(yaw));
  start.yaw = 0.0f;
  const FollowerRun right = drive(scene, start, goal);
  EXPECT_EQ(right.actions[0], sim::Action::TurnRight);
  EXPECT_EQ(right.actions[1], sim::Action::MoveForward);
  EXPECT_EQ(right.status, FollowerStatus::Arrived);
  EXPECT_LT(horizontal(right.poses.back().position, goal), 0.125f + 1e-4f);
}

TEST(ShortestPathFollower, PassesADoorway) {
  const auto scene = navbench::testing::prepareScene("door.glb", navbench::testing::twoRoomsWithDoor(0.9f));
  sim::Pose start;
  start.position = Eigen::Vector3f(-3.0f, 0.0f, -2.0f);
  start.yaw = 0.3f;
  const Eigen::Vector3f goal(3.0f, 0.0f, 2.0f);
  const FollowerRun run = drive(scene, start, goal);
  EXPECT_EQ(run.status, FollowerStatus::Arrived);
  EXPECT_LT(run.actions.size(), 200u);
  EXPECT_LT(horizontal(run.poses.back().position, goal), 0.125f + 1e-4f);
  // It crossed the wall plane inside the 0.9 m doorway.
  bool crossed = false;
  for (size_t i = 1; i < run.poses.size(); ++i) {
    const auto& a = run.poses[i - 1].position;
    const auto& b = run.poses[i].position;
    if (a.x() < 0.0f && b.x() >= 0.0f) {
      crossed = true;
      EXPECT_LT(std::fabs(0.5f * (a.z() + b.z())), 0.45f - 0.1f + 0.05f);
    }
  }
  EXPECT_TRUE(crossed);
  // Close to the geodesic: the walked length is at most 10% longer.
  const float geodesic = scene.geodesic->distance(start.position, goal);
  EXPECT_LT(run.walked, 1.1 * geodesic);
}

TEST(ShortestPathFollower, StopsWhenTheGoalIsUnreachable) {
  sim::Scene sealed = navbench::testing::boxRoom(-4, -3, 4, 3);
  navbench::testing::addObstacle(sealed, -0.1f, -3.0f, 0.1f, 3.0f);  // a wall with no door
  const auto scene = navbench::testing::prepareScene("sealed.glb", std::move(sealed));
  sim::Pose start;
  start.position = Eigen::Vector3f(-2, 0, 0);
  const FollowerRun run = drive(scene, start, Eigen::Vector3f(2, 0, 0));
  ASSERT_EQ(run.actions.size(), 1u);
  EXPECT_EQ(run.actions[0], sim::Action::Stop);
  EXPECT_EQ(run.status, FollowerStatus::Unreachable);
}

TEST(ShortestPathFollower, GetsAroundAnObstacleTheMapDoesNotKnow) {
  // The map is built from the empty room; the body collides with a box in
  // the straight line to the goal, so the follower must slide and escape.
  const sim::Scene empty = navbench::testing::boxRoom(-2, -6, 2, 1);
  sim::Scene cluttered = empty;
  navbench::testing::addObstacle(cluttered, -0.3f, -2.2f, 0.3f, -1.8f);
  const auto scene = navbench::testing::prepareScene("clutter.glb", std::move(cluttered), &empty);
  sim::Pose start;
  start.position = Eigen::Vector3f(0, 0, 0);
  const Eigen::Vector3f goal(0, 0, -5);
  const FollowerRun run = drive(scene, start, goal);
  EXPECT_GT(run.collisions, 0);  // it did run into the box
  EXPECT_GT(run.plans, 1);       // and replanned after
  EXPECT_EQ(run.status, FollowerStatus::Arrived);
  EXPECT_LT(run.actions.size(), 500u);
  EXPECT_LT(horizontal(run.poses.back().position, goal), 0.25f);
}

TEST(ShortestPathFollower, ReachesTheGoalFromEveryQuickPresetStart) {
  GeneratorConfig config;
  config.quotas = presetQuotas("quick");
  config.seed = 5;
  EpisodeGenerator generator(config);
  // Through the file format, as the evaluator sees the episodes.
  const auto& scenes = navbench::testing::generatorScenes();
  const std::string dir = ::testing::TempDir() + "/navbench_follower_quick";
  writeDataset(dir, generator.generate(scenes));
  const auto eps = readDataset(dir);
  ASSERT_EQ(eps.size(), 60u);
  std::map<std::string, const GeneratorScene*> by_id;
  for (const auto& s : scenes) by_id[s.scene_id] = &s;
  for (const Episode& e : eps) {
    SCOPED_TRACE(e.episode_id);
    const FollowerRun run = drive(*by_id.at(e.scene_id), e.start.toPose(), e.goal.toPose().position);
    EXPECT_EQ(run.status, FollowerStatus::Arrived);
    EXPECT_LT(run.actions.size(), 500u);
    const Eigen::Vector3f g = e.goal.toPose().position;
    EXPECT_LT((run.poses.back().position - g).norm(), 0.25f);
  }
}

TEST(ShortestPathFollower, ReachesTheGoalFromEveryQuickPresetStartInGeneratedHomes) {
  // Four homes of the built-in test set, made in memory.
  std::vector<GeneratorScene> homes;
  const auto set = scenes::sceneSet("test");
  for (int i : {0, 4, 8, 13}) {
    scenes::Home home = scenes::generateHome(set[i].seed, set[i].name);
    homes.push_back(navbench::testing::prepareScene(set[i].name + ".glb", std::move(home.scene)));
  }
  GeneratorConfig config;
  config.quotas = presetQuotas("quick");
  config.seed = 2;
  EpisodeGenerator generator(config);
  const auto eps = generator.generate(homes);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(generator.shortfall()[k], 0) << kAllSplits[k].name();
  ASSERT_EQ(eps.size(), 60u);
  std::map<std::string, const GeneratorScene*> by_id;
  for (const auto& s : homes) by_id[s.scene_id] = &s;
  for (const Episode& e : eps) {
    SCOPED_TRACE(e.scene_id + " " + e.split().name() + " " + e.episode_id);
    EXPECT_EQ(checkProtocol(e, *by_id.at(e.scene_id)->geodesic), "");
    const FollowerRun run = drive(*by_id.at(e.scene_id), e.start.toPose(), e.goal.toPose().position);
    EXPECT_EQ(run.status, FollowerStatus::Arrived);
    EXPECT_LT(run.actions.size(), 500u);
    EXPECT_LT((run.poses.back().position - e.goal.toPose().position).norm(), 0.25f);
  }
}
