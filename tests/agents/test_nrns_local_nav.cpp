// NRNS's local navigation in closed loop: the map built from rendered depth
// and the true pose, and the planner walking through a doorway it has to
// discover, to within 15 cm of a point in the next room.
#include "agents/nrns/LocalNav.h"
#include "agents/nrns/Ghosts.h"
#include "core/Error.h"
#include "sim/CollisionWorld.h"
#include "sim/Simulator.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <memory>

using namespace navbench;
using V = Eigen::Vector3f;
namespace fx = navbench::testing;

namespace {

std::unique_ptr<sim::Simulator> renderingSim(sim::Scene scene) {
  sim::SimulatorConfig config;  // depth only, small
  config.camera.width = 160;
  config.camera.height = 120;
  config.rgb = false;
  return fx::simulatorOf(std::move(scene), config);
}

}  // namespace

TEST(NrnsLocalMap, AWallAheadLandsAtItsDistance) {
  // The box room's north wall is at z = -3; from (0, 0) facing it (yaw 0
  // looks along -z), its cells lie 3 m ahead.
  auto sim = renderingSim(fx::boxRoom(-3, -3, 3, 3));
  sim::Pose p;
  const sim::Observation& o = sim->reset(p);
  nrns::LocalMap map;
  map.add(o.depth, p);
  const cv::Point wall = map.cellOf(V(0, 0, -2.99f)), before = map.cellOf(V(0, 0, -2.7f));
  EXPECT_EQ(map.cells().at<uint8_t>(wall), nrns::kObstacle);
  EXPECT_NE(map.cells().at<uint8_t>(before), nrns::kObstacle);
  EXPECT_EQ(map.cells().at<uint8_t>(map.cellOf(V(0, 0, 1.0f))), nrns::kUnseen);  // behind the agent
  EXPECT_THROW(map.add(cv::Mat(4, 4, CV_8U), p), Error);
}

TEST(NrnsLocalNav, WalksThroughADoorwayItHasToFind) {
  auto sim = renderingSim(fx::twoRoomsWithDoor(1.0f));
  sim::Pose p;
  p.position = V(-2.5f, 0, -1.8f);
  p.yaw = -1.2f;  // facing roughly towards +x, the wall, off the door
  const V target(2.0f, 0, 1.5f);
  nrns::LocalMap map;
  const sim::Observation* o = &sim->reset(p);
  int steps = 0, collisions = 0;
  for (; steps < 200; ++steps) {
    map.add(o->depth, o->pose);
    const sim::Action a = nrns::planStep(map, o->pose, target);
    if (a == sim::Action::Stop) break;
    o = &sim->step(a);
    collisions += o->collided ? 1 : 0;
  }
  const V end = sim->pose().position;
  EXPECT_LT(steps, 200);
  EXPECT_LE(std::hypot(end.x() - target.x(), end.z() - target.z()), 0.15f + 1e-4f) << end.transpose();
  EXPECT_GT(end.x(), 0.1f);  // in the other room: through the door
  EXPECT_LE(collisions, 3);
}
