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

TEST(NrnsLocalMap, AWindowsPassableCellsAreTheWholeMapsThere) {
  // Obstacles just outside a window still grow into it: the window's cells
  // equal the whole map's, computed over every cell.
  auto sim = renderingSim(fx::twoRoomsWithDoor(1.0f));
  sim::Pose p;
  p.position = V(-2.0f, 0, 0.0f);
  p.yaw = -1.5f;
  nrns::LocalMap map;
  map.add(sim->reset(p).depth, p);
  const cv::Mat whole = map.passable();
  // Around the wall it saw, at the map's corner and across its edge.
  const cv::Rect around_wall(map.cellOf(V(-1, 0, -1)) - cv::Point(25, 25), cv::Size(50, 50));
  for (const cv::Rect& w : {around_wall, cv::Rect(0, 0, 30, 30), cv::Rect(470, 100, 40, 40)}) {
    const cv::Rect clipped = w & cv::Rect(0, 0, whole.cols, whole.rows);
    const cv::Mat part = map.passable(w);
    ASSERT_EQ(part.size(), clipped.size());
    EXPECT_EQ(cv::countNonZero(part != whole(clipped)), 0) << w;
  }
  EXPECT_GT(cv::countNonZero(map.passable(around_wall) == 0), 0);  // the wall it saw is there to test
}
