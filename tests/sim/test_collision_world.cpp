// CollisionWorld against scenes whose geometry is known exactly
// (tests/support/TestScenes.h) and against a real game level (nav_test.obj).
#include "scenes/MeshBuilder.h"
#include "scenes/MeshLoader.h"
#include "sim/CollisionWorld.h"
#include "sim/Pose.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>
#include <vector>

using namespace navbench;
using sim::CollisionWorld;
using V = Eigen::Vector3f;
namespace fx = navbench::testing;

namespace {

constexpr float kRadius = 0.1f;  // AgentShape default
constexpr float kStep = 0.25f;   // MOVE_FORWARD

// Uniform float in [0, 1) from the raw engine output (platform independent).
float unit(std::mt19937_64& rng) { return static_cast<float>(rng() >> 40) * (1.0f / 16777216.0f); }

V heading(float yaw) { return V(-std::sin(yaw), 0.0f, -std::cos(yaw)); }

// A lone square platform, top at y = 0, x and z in [-1, 1]; no walls.
sim::Scene platform() {
  sim::Scene s;
  s.name = "platform";
  s.source = "generated";
  s.meshes.resize(1);
  scenes::addBox(s.meshes[0], V(-1, -0.2f, -1), V(1, 0, 1));
  return s;
}

}  // namespace

TEST(CollisionWorld, CountsEveryTriangle) {
  const sim::Scene scene = fx::boxRoom(-2, -2, 2, 2);
  const CollisionWorld world(scene);
  EXPECT_EQ(world.triangleCount(), scene.triangleCount());
  EXPECT_FLOAT_EQ(world.agent().radius, kRadius);
  EXPECT_FLOAT_EQ(world.agent().height, 1.5f);
}

TEST(CollisionWorld, RaycastDistanceMatchesWalls) {
  const CollisionWorld world(fx::boxRoom(-2, -3, 2, 3));
  const V eye(0.5f, 1.0f, 0.0f);
  EXPECT_NEAR(world.raycast(eye, V(1, 0, 0)), 1.5f, 1e-3f);   // east wall x = 2
  EXPECT_NEAR(world.raycast(eye, V(-1, 0, 0)), 2.5f, 1e-3f);  // west wall x = -2
  EXPECT_NEAR(world.raycast(eye, V(0, 0, -1)), 3.0f, 1e-3f);  // north wall z = -3
  EXPECT_NEAR(world.raycast(eye, V(0, -1, 0)), 1.0f, 1e-3f);  // floor
  EXPECT_NEAR(world.raycast(eye, V(0, 1, 0)), 1.5f, 1e-3f);   // ceiling at 2.5
  // Not normalised: the direction is normalised internally.
  EXPECT_NEAR(world.raycast(eye, V(3, 0, 0)), 1.5f, 1e-3f);
  // Towards the east wall at 45 degrees in the floor plane: 1.5 * sqrt(2).
  EXPECT_NEAR(world.raycast(eye, V(1, 0, 1).normalized()), 1.5f * std::sqrt(2.0f), 1e-3f);
  EXPECT_TRUE(std::isinf(world.raycast(eye, V(1, 0, 0), 1.0f)));
  EXPECT_TRUE(std::isinf(world.raycast(eye, V(0, 0, 0))));
}

TEST(CollisionWorld, FloorBelowFindsFloorAndObstacleTops) {
  sim::Scene scene = fx::boxRoom(-2, -2, 2, 2);
  fx::addObstacle(scene, 1.0f, 1.0f, 1.5f, 1.5f, 0.5f);
  const CollisionWorld world(scene);
  const auto floor = world.floorBelow(V(0.3f, 1.0f, -0.7f));
  ASSERT_TRUE(floor.has_value());
  EXPECT_NEAR(*floor, 0.0f, 1e-4f);
  const auto top = world.floorBelow(V(1.25f, 1.0f, 1.25f));
  ASSERT_TRUE(top.has_value());
  EXPECT_NEAR(*top, 0.5f, 1e-4f);
  EXPECT_FALSE(world.floorBelow(V(0, 1.0f, 0), 0.5f).has_value());  // floor is 1 m down
  EXPECT_FALSE(world.floorBelow(V(10, 1.0f, 0)).has_value());       // outside the house
}

TEST(CollisionWorld, IsFreeRespectsWallsObstaclesAndBodyHeight) {
  sim::Scene scene = fx::boxRoom(-2, -2, 2, 2);
  fx::addObstacle(scene, 0.5f, 0.5f, 1.0f, 1.0f);           // pillar
  fx::addObstacle(scene, -1.0f, 0.5f, -0.5f, 1.0f, 0.15f);  // low step, under max_climb
  scenes::addBox(scene.meshes[3], V(-1.0f, 1.4f, -1.0f), V(-0.5f, 1.6f, -0.5f));  // head-high shelf
  const CollisionWorld world(scene);

  EXPECT_TRUE(world.isFree(V(0, 0, 0)));
  EXPECT_FALSE(world.isFree(V(0.75f, 0, 0.75f)));           // inside the pillar
  EXPECT_FALSE(world.isFree(V(0.45f, 0, 0.75f)));           // 5 cm from its face
  EXPECT_TRUE(world.isFree(V(0.38f, 0, 0.75f)));            // 12 cm from its face
  EXPECT_FALSE(world.isFree(V(2.0f - 0.09f, 0, 0)));        // within radius of the east wall
  EXPECT_FALSE(world.isFree(V(2.0f - 0.095f, 0, 0)));
  EXPECT_TRUE(world.isFree(V(2.0f - 0.105f, 0, 0)));
  EXPECT_FALSE(world.isFree(V(-1.95f, 0, -1.95f)));         // corner
  EXPECT_TRUE(world.isFree(V(-0.75f, 0, 0.75f)));           // over the low step
  EXPECT_FALSE(world.isFree(V(-0.75f, 0, -0.75f)));         // under the shelf: head hits it
  EXPECT_FALSE(world.isFree(V(0, 1.2f, 0)));                // head through the ceiling
  EXPECT_FALSE(world.isFree(V(NAN, 0, 0)));
}

TEST(CollisionWorld, FullStepInTheOpenMovesExactly) {
  const CollisionWorld world(fx::boxRoom(-2, -2, 2, 2));
  const auto r = world.move(V(0, 0, 0), V(0, 0, -kStep));
  EXPECT_FALSE(r.collided);
  EXPECT_NEAR(r.distance, kStep, 1e-6f);
  EXPECT_NEAR(r.position.x(), 0.0f, 1e-6f);
  EXPECT_NEAR(r.position.y(), 0.0f, 1e-6f);
  EXPECT_NEAR(r.position.z(), -kStep, 1e-6f);
  // Any vertical part of the displacement is ignored: moves are horizontal.
  const auto r2 = world.move(V(0.5f, 0, 0.5f), V(kStep, 0.3f, 0));
  EXPECT_NEAR(r2.distance, kStep, 1e-6f);
  EXPECT_NEAR(r2.position.y(), 0.0f, 1e-6f);
}

TEST(CollisionWorld, WalkingIntoAWallNeverPenetratesIt) {
  const CollisionWorld world(fx::boxRoom(-2, -2, 2, 2));
  V feet(0, 0, 0.3f);
  int collisions = 0;
  for (int i = 0; i < 40; ++i) {
    const auto r = world.move(feet, V(kStep, 0, 0));
    feet = r.position;
    collisions += r.collided;
    ASSERT_LT(feet.x(), 2.0f) << "step " << i;                 // never on the far side
    ASSERT_GE(2.0f - feet.x(), kRadius - 1e-4f) << "step " << i;
    ASSERT_TRUE(world.isFree(feet)) << "step " << i;
    ASSERT_NEAR(feet.z(), 0.3f, 1e-5f);                          // head-on: no sideways slide
    ASSERT_NEAR(feet.y(), 0.0f, 1e-5f);
    if (i >= 8) {
      EXPECT_TRUE(r.collided);
      EXPECT_LT(r.distance, 1e-3f);
    }
  }
  // It did reach the wall (stopped within a centimetre of contact).
  EXPECT_LT(2.0f - feet.x(), kRadius + 0.01f);
  EXPECT_GE(collisions, 32);
}

TEST(CollisionWorld, SlidingAlongAWallAt45DegreesMakesProgress) {
  const CollisionWorld world(fx::boxRoom(-2, -2, 2, 2));
  const float c45 = std::cos(sim::kPi / 4);
  const V step = V(1, 0, -1).normalized() * kStep;  // towards +x and the north wall z = -2
  V feet(-1.5f, 0, -1.0f);
  int sliding = 0;
  for (int i = 0; i < 12; ++i) {
    const auto r = world.move(feet, step);
    ASSERT_GE(r.position.z() + 2.0f, kRadius - 1e-4f) << "step " << i;
    ASSERT_TRUE(world.isFree(r.position));
    if (feet.z() + 2.0f < kRadius + 0.01f) {
      // Already at the wall: the step slides, keeping step * cos45 along it.
      EXPECT_TRUE(r.collided) << "step " << i;
      EXPECT_NEAR(r.position.x() - feet.x(), kStep * c45, 2e-3f) << "step " << i;
      EXPECT_NEAR(r.distance, kStep * c45, 2e-3f);
      ++sliding;
    }
    feet = r.position;
  }
  EXPECT_GE(sliding, 6);
  // Total: 12 steps of kStep * cos45 along x, whether free or sliding.
  EXPECT_NEAR(feet.x(), -1.5f + 12 * kStep * c45, 0.02f);
}

TEST(CollisionWorld, PassesAnEightyCentimetreDoorway) {
  const CollisionWorld world(fx::twoRoomsWithDoor(0.8f));
  V feet(-2.0f, 0, 0);
  for (int i = 0; i < 16; ++i) {
    const auto r = world.move(feet, V(kStep, 0, 0));
    EXPECT_FALSE(r.collided) << "step " << i;
    EXPECT_NEAR(r.distance, kStep, 1e-5f);
    feet = r.position;
  }
  EXPECT_NEAR(feet.x(), 2.0f, 1e-4f);
  EXPECT_NEAR(feet.z(), 0.0f, 1e-5f);
}

TEST(CollisionWorld, DoorwayNarrowerThanTheBodyBlocks) {
  const CollisionWorld world(fx::twoRoomsWithDoor(0.18f));  // body is 0.2 wide
  V feet(-2.0f, 0, 0);
  for (int i = 0; i < 16; ++i) feet = world.move(feet, V(kStep, 0, 0)).position;
  // Stopped where the body touches both door jambs (vertical edges at
  // x = -0.1, z = +-0.09): centre sqrt(r^2 - 0.09^2) short of the wall face.
  const float touch = -0.1f - std::sqrt(kRadius * kRadius - 0.09f * 0.09f);
  EXPECT_LE(feet.x(), touch + 1e-4f);
  EXPECT_GE(feet.x(), touch - 0.02f);
  EXPECT_NEAR(feet.z(), 0.0f, 1e-3f);
  EXPECT_TRUE(world.isFree(feet));
}

TEST(CollisionWorld, NoFloorMeansNoMove) {
  const CollisionWorld world(platform());
  const V edge(0.9f, 0, 0);
  const auto r = world.move(edge, V(kStep, 0, 0));  // centre would be over the void
  EXPECT_EQ(r.position, edge);
  EXPECT_FLOAT_EQ(r.distance, 0.0f);
  EXPECT_TRUE(r.collided);
  // Along the edge is fine.
  const auto along = world.move(edge, V(0, 0, kStep));
  EXPECT_FALSE(along.collided);
  EXPECT_NEAR(along.position.z(), kStep, 1e-6f);
}

TEST(CollisionWorld, ClimbsLowStepsAndStopsAtHighOnes) {
  sim::Scene scene = fx::boxRoom(-2, -2, 2, 2);
  fx::addObstacle(scene, 0.5f, -2.0f, 2.0f, -1.0f, 0.15f);  // a 15 cm step
  fx::addObstacle(scene, 0.5f, 1.0f, 2.0f, 2.0f, 0.3f);     // a 30 cm block
  const CollisionWorld world(scene);

  // Up the low step: after a move whose end lies over it, the feet are on top.
  auto up = world.move(V(0.3f, 0, -1.5f), V(kStep, 0, 0));
  EXPECT_NEAR(up.position.x(), 0.55f, 1e-5f);
  EXPECT_NEAR(up.position.y(), 0.15f, 1e-4f);
  EXPECT_FALSE(up.collided);
  // ...and back down.
  auto down = world.move(up.position, V(-kStep, 0, 0));
  EXPECT_NEAR(down.position.y(), 0.0f, 1e-4f);

  // The 30 cm block is taller than max_climb: a wall.
  V feet(0.0f, 0, 1.5f);
  for (int i = 0; i < 4; ++i) feet = world.move(feet, V(kStep, 0, 0)).position;
  EXPECT_NEAR(feet.y(), 0.0f, 1e-5f);
  EXPECT_LE(feet.x(), 0.5f - kRadius + 1e-4f);
  EXPECT_GE(feet.x(), 0.5f - kRadius - 0.01f);
}

TEST(CollisionWorld, WalksUpARampOnItsSurface) {
  // A 20-degree ramp rising along -z from z = 0 to z = -2, then a landing.
  const float slope = std::tan(sim::kPi / 9);
  sim::Scene s;
  s.source = "generated";
  s.meshes.resize(1);
  const float top = 2.0f * slope;
  scenes::addQuad(s.meshes[0], V(-1, 0, 1), V(1, 0, 1), V(1, 0, 0), V(-1, 0, 0));
  scenes::addQuad(s.meshes[0], V(-1, 0, 0), V(1, 0, 0), V(1, top, -2), V(-1, top, -2));
  scenes::addQuad(s.meshes[0], V(-1, top, -2), V(1, top, -2), V(1, top, -4), V(-1, top, -4));
  const CollisionWorld world(s);
  V feet(0, 0, 0.5f);
  for (int i = 0; i < 12; ++i) {
    const auto r = world.move(feet, V(0, 0, -kStep));
    ASSERT_FALSE(r.collided) << "step " << i;
    feet = r.position;
    const float expected = std::clamp(-feet.z(), 0.0f, 2.0f) * slope;
    ASSERT_NEAR(feet.y(), expected, 2e-3f) << "step " << i << " z " << feet.z();
  }
  EXPECT_NEAR(feet.z(), 0.5f - 12 * kStep, 1e-3f);
  EXPECT_NEAR(feet.y(), top, 1e-3f);
}

namespace {

// A deterministic random walk: 70% forward, else a random new heading.
std::vector<V> randomWalk(const CollisionWorld& world, V feet, uint64_t seed, int steps) {
  std::mt19937_64 rng(seed);
  float yaw = 0.0f;
  std::vector<V> trail;
  trail.reserve(steps);
  for (int i = 0; i < steps; ++i) {
    if (unit(rng) < 0.3f) yaw = unit(rng) * 2.0f * sim::kPi;
    feet = world.move(feet, heading(yaw) * kStep).position;
    trail.push_back(feet);
  }
  return trail;
}

}  // namespace

TEST(CollisionWorld, ConcurrentMovesGiveTheSameAnswers) {
  sim::Scene scene = fx::twoRoomsWithDoor(1.0f);
  fx::addObstacle(scene, 1.0f, 1.0f, 1.6f, 1.4f);
  fx::addObstacle(scene, -2.5f, -1.5f, -2.0f, 0.5f, 0.8f);
  const CollisionWorld world(scene);
  constexpr int kThreads = 4, kSteps = 1500;
  const std::vector<V> reference = randomWalk(world, V(-3, 0, 0), 7, kSteps);
  std::vector<std::vector<V>> trails(kThreads);
  std::vector<std::thread> workers;
  for (int t = 0; t < kThreads; ++t) {
    workers.emplace_back([&, t] { trails[t] = randomWalk(world, V(-3, 0, 0), 7, kSteps); });
  }
  for (auto& w : workers) w.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(trails[t].size(), reference.size());
    for (int i = 0; i < kSteps; ++i) ASSERT_EQ(trails[t][i], reference[i]) << "thread " << t << " step " << i;
  }
  // The walk went somewhere and stayed legal.
  for (const V& p : reference) ASSERT_TRUE(world.isFree(p));
}

TEST(CollisionWorld, RandomWalksOnARealLevelStayFreeAndOnTheFloor) {
  const sim::Scene scene = scenes::loadScene(NAVBENCH_TEST_DATA "/external/nav_test.obj");
  const CollisionWorld world(scene);
  const sim::Aabb box = scene.bounds();
  std::mt19937_64 rng(2024);

  // Start poses: random columns, dropped onto the highest surface, kept if free.
  std::vector<V> starts;
  for (int tries = 0; tries < 4000 && starts.size() < 24; ++tries) {
    const V top(box.min.x() + unit(rng) * (box.max.x() - box.min.x()), box.max.y() + 1.0f,
                box.min.z() + unit(rng) * (box.max.z() - box.min.z()));
    const auto y = world.floorBelow(top, box.max.y() - box.min.y() + 2.0f);
    if (!y) continue;
    const V feet(top.x(), *y, top.z());
    if (world.isFree(feet)) starts.push_back(feet);
  }
  ASSERT_GE(starts.size(), 10u);

  int moved = 0, climbed = 0;
  for (size_t s = 0; s < starts.size(); ++s) {
    V feet = starts[s];
    float yaw = unit(rng) * 2.0f * sim::kPi;
    for (int i = 0; i < 300; ++i) {
      if (unit(rng) < 0.25f) yaw = unit(rng) * 2.0f * sim::kPi;
      const auto r = world.move(feet, heading(yaw) * kStep);
      ASSERT_TRUE(world.isFree(r.position)) << "start " << s << " step " << i;
      const auto floor = world.floorBelow(r.position + V(0, 0.01f, 0), 0.05f);
      ASSERT_TRUE(floor.has_value()) << "start " << s << " step " << i;
      ASSERT_NEAR(*floor, r.position.y(), 1e-3f);
      ASSERT_LE(r.distance, kStep + 1e-5f);
      moved += r.distance > 0.01f;
      climbed += std::abs(r.position.y() - feet.y()) > 0.02f;
      feet = r.position;
    }
  }
  EXPECT_GT(moved, 1000);   // the walks really went places...
  EXPECT_GT(climbed, 10);   // ...including up and down ramps and stairs
}
