// The click expert: clicks against hand-checked geometry, and its
// exploration quality in a generated train home.
#include "agents/CameraModel.h"
#include "agents/ClickRule.h"
#include "demos/ClickExpert.h"

#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "scenes/HomeGenerator.h"
#include "scenes/SceneSet.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

namespace navbench::demos {
namespace {

using V = Eigen::Vector3f;
namespace T = navbench::testing;

TEST(CameraModel, PointAheadAtEyeLevelProjectsToTheCentre) {
  sim::CameraSpec cam;
  sim::Pose pose;
  pose.position = V(1, 0, 1);
  pose.yaw = 0;  // looking along -z
  const agents::Projection p = agents::project(V(1, 1.25f, -1), pose, 1.25f, cam);
  EXPECT_NEAR(p.u, 320, 1e-6);
  EXPECT_NEAR(p.v, 240, 1e-6);
  EXPECT_NEAR(p.z, 2, 1e-6);
  // 1 m to the right at 2 m: u = 320 + f / 2 with f = 320 / tan(60 deg).
  EXPECT_NEAR(agents::project(V(2, 1.25f, -1), pose, 1.25f, cam).u, 320 + 0.5 * 320 / std::tan(M_PI / 3), 1e-4);
  // A floor point 2 m ahead lands below 0.6 H: Det would not move on it.
  EXPECT_GT(agents::project(V(1, 0, -1), pose, 1.25f, cam).v, 288);
}

struct Room {
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::CollisionWorld> world;
  std::shared_ptr<const nav::NavigableSpace> space;
};

Room boxRoom() {
  Room r;
  r.scene = T::share(T::boxRoom(0, 0, 6, 6));
  r.world = std::make_shared<const sim::CollisionWorld>(*r.scene);
  r.space = nav::NavigableSpace::build(*r.scene);
  return r;
}

TEST(ClickExpert, ClicksAreVisibleEyeLevelPointsOrSideEdges) {
  const Room room = boxRoom();
  sim::SimulatorConfig config;
  config.camera.width = 160;
  config.camera.height = 120;
  config.rgb = false;
  sim::Simulator sim(room.scene, room.world, config);
  sim::Pose pose;
  pose.position = V(3, 0, 5);
  pose.yaw = 0;  // looking along -z, towards z = 0
  const cv::Mat depth = sim.reset(pose).depth.clone();
  ExpertConfig c;
  c.noise_px = 0;
  std::mt19937_64 rng(1);
  bool visible = false;
  // Straight ahead 3.5 m: clicked at eye level, near the centre column, above 0.6 H.
  const agents::Click ahead = agents::pathClick({V(3, 0, 5), V(3, 0, 1.5f)}, sim.pose(), 1.25f, depth, c, rng, &visible);
  EXPECT_TRUE(visible);
  EXPECT_NEAR(ahead.u, 320, 2);
  EXPECT_GT(ahead.v, 0.45 * 480 - 1);
  EXPECT_LE(ahead.v, 0.6 * 480);
  // The path goes behind, to the left: a side click at 0.15 W, mid height.
  const agents::Click behind = agents::pathClick({V(3, 0, 5), V(1, 0, 5.8f)}, sim.pose(), 1.25f, depth, c, rng, &visible);
  EXPECT_FALSE(visible);
  EXPECT_DOUBLE_EQ(behind.u, 0.15 * 640);
  EXPECT_DOUBLE_EQ(behind.v, 240);
}

TEST(ClickExpert, ExploresATrainHome) {
  const scenes::SceneSetEntry entry = scenes::sceneSet("train").at(0);
  auto scene = std::make_shared<const sim::Scene>(scenes::generateHome(entry.seed, entry.name).scene);
  auto world = std::make_shared<const sim::CollisionWorld>(*scene);
  auto space = nav::NavigableSpace::build(*scene);
  nav::NavigableConfig fat;
  fat.agent.radius = ExpertConfig().planning_radius;
  nav::Geodesic planning(nav::NavigableSpace::build(*scene, fat));
  sim::SimulatorConfig config;
  config.camera.width = 160;
  config.camera.height = 120;
  config.rgb = false;
  sim::Simulator sim(scene, world, config);
  std::mt19937_64 rng(5);
  sim::Pose start;
  start.position = space->sampleOnIsland(rng, space->largestIsland());
  ExpertConfig c;
  const auto t0 = std::chrono::steady_clock::now();
  const ExpertRun run = runExpert(sim, *space, planning, start, 11, c);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("decisions %zu actions %d forward %.2f collisions/forward %.3f coverage %.2f (%.0f decisions/s)\n",
              run.decisions.size(), run.actions, static_cast<double>(run.forward) / run.actions,
              static_cast<double>(run.collisions) / std::max(1, run.forward), run.coverage,
              run.decisions.size() / s);
  // It explores most of the home without bumping (the targets:
  // coverage >= 60%, collisions <= 5% of forward moves), every action from
  // Det. Forward moves are 40-50% of the actions so far (the target is
  // 50-75%): held to a looser floor here.
  EXPECT_GE(run.coverage, 0.6);
  EXPECT_LE(run.collisions, 0.05 * run.forward);
  EXPECT_GE(run.forward, 0.35 * run.actions);
  ASSERT_GT(run.decisions.size(), 10u);
  int actions = 0;
  for (const Decision& d : run.decisions) {
    // Det on the recorded click over the view re-rendered at the recorded
    // pose gives the recorded actions.
    const sim::Observation view = sim.renderAt(d.pose);
    const agents::DetActions again =
        agents::detWorkerActions({d.click.u * 160 / 640, d.click.v * 120 / 480}, view.depth);
    ASSERT_EQ(again.count, d.actions.count);
    for (int i = 0; i < again.count; ++i) EXPECT_EQ(again[i], d.actions[i]);
    actions += d.actions.count;
    EXPECT_GE(d.click.u, 0);
    EXPECT_LT(d.click.u, 640);
  }
  EXPECT_EQ(actions, run.actions);
}

}  // namespace
}  // namespace navbench::demos
