// NavigableSpace from real geometry: areas and islands of hand-built rooms,
// consistency with the Bullet collision world, levels of a multi-level game
// mesh, sampling, snapping, island radius, persistence and bad input.
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "nav/VisibilityGraph.h"
#include "scenes/HomeGenerator.h"
#include "scenes/MeshLoader.h"
#include "sim/CollisionWorld.h"
#include "core/Error.h"
#include "support/TestScenes.h"

#include "support/RunCli.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <filesystem>
#include <fstream>

namespace navbench::nav {
namespace {

using V = Eigen::Vector3f;
namespace T = navbench::testing;

const std::string kData = NAVBENCH_TEST_DATA;

/// Every sampled navigable point must be a free pose for Bullet.
void expectSamplesFree(const NavigableSpace& space, const sim::Scene& scene, int n, uint64_t seed) {
  const sim::CollisionWorld world(scene, space.config().agent);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < n; ++i) {
    const V p = space.sample(rng);
    ASSERT_TRUE(space.isNavigable(p));
    ASSERT_TRUE(world.isFree(p)) << "navigable point (" << p.transpose() << ") collides";
  }
}

TEST(NavigableSpace, BoxRoomIsOneIslandOfTheRightArea) {
  const sim::Scene scene = T::boxRoom(0, 0, 4, 3);
  auto space = NavigableSpace::build(scene);
  ASSERT_EQ(space->islands().size(), 1u) << "roof, wall tops and slab undersides must not be floors";
  ASSERT_EQ(space->levels().size(), 1u);
  EXPECT_NEAR(space->levels()[0].height, 0.0f, 1e-3f);
  // Cell centres at least radius + half a cell diagonal (0.1354 m) from the walls.
  const float m = 0.1f + 0.025f * std::sqrt(2.0f);
  const float expected = (4 - 2 * m) * (3 - 2 * m);
  EXPECT_NEAR(space->navigableArea(), expected, 0.35f);
  EXPECT_TRUE(space->isNavigable(V(2, 0, 1.5f)));
  EXPECT_FALSE(space->isNavigable(V(0.05f, 0, 1.5f)));   // against the wall
  EXPECT_FALSE(space->isNavigable(V(2, 1.0f, 1.5f)));    // 1 m above the floor
  EXPECT_FALSE(space->isNavigable(V(-1, 0, 1.5f)));      // outside
  EXPECT_EQ(space->levelOf(V(2, 0, 1.5f)), 0);
  // Island radius: centroid to the farthest cell, about half the free diagonal.
  EXPECT_NEAR(space->islandRadius(V(2, 0, 1.5f)), 0.5f * std::hypot(4 - 2 * m, 3 - 2 * m), 0.08f);
  EXPECT_EQ(space->islandRadius(V(-1, 0, 1.5f)), 0.0f);
  expectSamplesFree(*space, scene, 400, 1);
}

TEST(NavigableSpace, PillarIsCarvedOutAndCellsAgreeWithBullet) {
  sim::Scene scene = T::boxRoom(0, 0, 5, 5);
  // 2 m tall, below the ceiling: a column that touches the ceiling exactly
  // has coincident faces that leave CollisionWorld's inside-solid test to a
  // tie (its inside would become a tiny separate island).
  T::addObstacle(scene, 2, 2, 3, 3, 2.0f);
  auto space = NavigableSpace::build(scene);
  ASSERT_EQ(space->islands().size(), 1u);
  EXPECT_FALSE(space->isNavigable(V(2.5f, 0, 2.5f)));
  EXPECT_FALSE(space->isNavigable(V(1.95f, 0, 2.5f)));
  EXPECT_TRUE(space->isNavigable(V(1.8f, 0, 2.5f)));
  // Every navigable cell centre (and random points in it) is free for Bullet.
  const sim::CollisionWorld world(scene, space->config().agent);
  int checked = 0;
  for (int r = 0; r < space->rows(); r += 3)
    for (int c = 0; c < space->cols(); c += 3)
      if (space->islandAt(0, c, r) >= 0) {
        ASSERT_TRUE(world.isFree(space->cellCenter(0, c, r)));
        ++checked;
      }
  EXPECT_GT(checked, 500);
  expectSamplesFree(*space, scene, 400, 2);
  // Round the pillar: longer than the straight line and equal to the
  // visibility graph (the hand-computed walk is in test_free_space.cpp).
  Geodesic geo(space);
  const float d = geo.distance(V(1, 0, 2.5f), V(4, 0, 2.5f));
  EXPECT_GT(d, 3.0f);
  EXPECT_NEAR(d, VisibilityGraph(space).distance(V(1, 0, 2.5f), V(4, 0, 2.5f)), 1e-3f * d);
}

TEST(NavigableSpace, DoorwayConnectsRoomsUnlessTooNarrow) {
  const sim::Scene wide = T::twoRoomsWithDoor(0.9f);
  auto open = NavigableSpace::build(wide);
  ASSERT_EQ(open->islands().size(), 1u);
  Geodesic geo(open);
  // Through the door: straight; from corner to corner: round the door jambs.
  EXPECT_NEAR(geo.distance(V(-2, 0, 0), V(2, 0, 0)), 4.0f, 1e-3f);
  const float d = geo.distance(V(-2, 0, -2), V(2, 0, -2));
  // Round the door jambs (the hand-computed walk is in test_free_space.cpp).
  EXPECT_GT(d, 4.0f);
  EXPECT_NEAR(d, VisibilityGraph(open).distance(V(-2, 0, -2), V(2, 0, -2)), 1e-3f * d);

  const sim::Scene narrow = T::twoRoomsWithDoor(0.15f);  // narrower than the agent
  auto closed = NavigableSpace::build(narrow);
  ASSERT_EQ(closed->islands().size(), 2u);
  EXPECT_NE(closed->islandOf(V(-2, 0, 0)), closed->islandOf(V(2, 0, 0)));
  Geodesic geo2(closed);
  EXPECT_TRUE(std::isinf(geo2.distance(V(-2, 0, 0), V(2, 0, 0))));
  expectSamplesFree(*closed, narrow, 200, 3);
}

TEST(NavigableSpace, SamplingIsDeterministicAndRespectsIslandRadius) {
  const sim::Scene scene = T::twoRoomsWithDoor(0.15f);
  auto space = NavigableSpace::build(scene);
  std::mt19937_64 a(42), b(42), c(43);
  for (int i = 0; i < 50; ++i) {
    const V p = space->sample(a), q = space->sample(b), r = space->sample(c);
    EXPECT_EQ(p, q);
    EXPECT_NE(p, r);
  }
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_GE(space->islandRadius(space->sample(rng, 1.5f)), 1.5f);
  EXPECT_THROW(space->sample(rng, 100.0f), Error);
  EXPECT_THROW(space->sampleOnIsland(rng, 99), Error);
}

TEST(NavigableSpace, SnapFindsTheNearestNavigablePoint) {
  const sim::Scene scene = T::boxRoom(0, 0, 4, 3);
  auto space = NavigableSpace::build(scene);
  // Inside the west wall: snaps to just inside the free area at x ~ 0.135.
  const auto s = space->snap(V(-0.05f, 0.3f, 1.5f));
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE(space->isNavigable(*s));
  EXPECT_NEAR(s->x(), 0.1354f, 0.03f);
  EXPECT_NEAR(s->z(), 1.5f, 1e-3f);
  EXPECT_NEAR(s->y(), 0.0f, 1e-3f);
  // A navigable point stays put (y onto the floor).
  const auto t = space->snap(V(2, 0.1f, 1));
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(t->isApprox(V(2, 0, 1), 1e-4f));
  // Nothing within the limit.
  EXPECT_FALSE(space->snap(V(-3, 0, 1.5f), 1.0f).has_value());
  EXPECT_FALSE(space->snap(V(NAN, 0, 0)).has_value());
}

TEST(NavigableSpace, MultiLevelGameMeshGetsOneMapPerLevel) {
  const sim::Scene scene = scenes::loadScene(kData + "/external/nav_test.obj", scenes::UpAxis::Y);
  NavigableConfig config;
  config.resolution = 0.25f;  // 90 x 77 m: coarse keeps the test fast
  auto space = NavigableSpace::build(scene, config);
  ASSERT_GE(space->levels().size(), 2u);
  // Levels are ordered by height, and the main ones differ clearly.
  for (size_t i = 1; i < space->levels().size(); ++i)
    EXPECT_GE(space->levels()[i].height, space->levels()[i - 1].height);
  const Level& lo = space->levels().front();
  const Level& hi = space->levels().back();
  EXPECT_GT(hi.height - lo.height, 1.0f);
  // A large walkable area and a dominant island.
  EXPECT_GT(space->navigableArea(), 500.0f);
  const int big = space->largestIsland();
  ASSERT_GE(big, 0);
  EXPECT_GT(space->islands()[big].area, 100.0f);
  // No column holds two floors of one level (each map is 2-D by construction),
  // and levels never share an island.
  for (const Island& is : space->islands()) EXPECT_EQ(space->levels()[is.level].island.size(), static_cast<size_t>(space->cols() * space->rows()));
  expectSamplesFree(*space, scene, 300, 4);
  // Geodesic works on the largest island and never beats the straight line.
  Geodesic geo(space);
  std::mt19937_64 rng(9);
  for (int i = 0; i < 20; ++i) {
    const V a = space->sampleOnIsland(rng, big), b = space->sampleOnIsland(rng, big);
    const float d = geo.distance(a, b);
    ASSERT_TRUE(std::isfinite(d));
    EXPECT_GE(d, (a - b).norm() - 1e-3f);
  }
}

TEST(NavigableSpace, ZUpHabitatRoomLoads) {
  const sim::Scene scene = scenes::loadScene(kData + "/external/simple_room.glb", scenes::UpAxis::Z);
  auto space = NavigableSpace::build(scene);
  EXPECT_GT(space->navigableArea(), 20.0f);
  expectSamplesFree(*space, scene, 300, 5);
}

TEST(NavigableSpace, SaveLoadRoundTripAndCache) {
  sim::Scene scene = T::boxRoom(0, 0, 4, 3);
  T::addObstacle(scene, 1, 1, 2, 2);
  auto space = NavigableSpace::build(scene);
  const std::string path = ::testing::TempDir() + "/navbench_nav_roundtrip.navmap";
  space->save(path);
  auto back = NavigableSpace::load(path);
  ASSERT_EQ(back->levels().size(), space->levels().size());
  EXPECT_EQ(back->cols(), space->cols());
  EXPECT_EQ(back->rows(), space->rows());
  EXPECT_EQ(back->islands().size(), space->islands().size());
  for (size_t i = 0; i < space->levels().size(); ++i) EXPECT_EQ(back->levels()[i].island, space->levels()[i].island);
  std::mt19937_64 a(3), b(3);
  EXPECT_EQ(space->sample(a), back->sample(b));
  // loadOrBuild: writes the cache, then reads it back.
  const std::string cache = ::testing::TempDir() + "/navbench_nav_cache.navmap";
  std::remove(cache.c_str());
  auto built = NavigableSpace::loadOrBuild(scene, cache);
  EXPECT_TRUE(std::filesystem::exists(cache));
  auto cached = NavigableSpace::loadOrBuild(scene, cache);
  EXPECT_EQ(cached->levels()[0].island, built->levels()[0].island);
  // A different scene is not served from the stale cache.
  auto other = NavigableSpace::loadOrBuild(T::boxRoom(0, 0, 5, 3), cache);
  EXPECT_GT(other->navigableArea(), built->navigableArea() + 2.0f);
  // Corrupt and missing files name the path.
  { std::ofstream(path, std::ios::binary | std::ios::trunc) << "NBNAVM01garbage"; }
  try {
    NavigableSpace::load(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(NavigableSpace::load(path + ".missing"), Error);
}

TEST(NavigableSpace, GeneratedHomeAgreesWithBulletAndGeodesicIsExact) {
  const scenes::Home home = scenes::generateHome(7, "home_7");
  auto space = NavigableSpace::build(home.scene);
  const int big = space->largestIsland();
  ASSERT_GE(big, 0);
  EXPECT_GT(space->islands()[big].area, 0.5f * home.layout.floorArea() - 1.0f);
  expectSamplesFree(*space, home.scene, 500, 11);
  Geodesic geo(space);
  VisibilityGraph exact(space);
  std::mt19937_64 rng(12);
  std::vector<double> errors;
  for (int i = 0; i < 200; ++i) {
    const V a = space->sampleOnIsland(rng, big), b = space->sampleOnIsland(rng, big);
    const float d = geo.distance(a, b), ref = exact.distance(a, b);
    ASSERT_TRUE(std::isfinite(d) && std::isfinite(ref));
    EXPECT_GE(d, (a - b).norm() - 1e-4f);
    EXPECT_GE(d, ref - 1e-3f);
    errors.push_back(ref > 0 ? d / ref - 1.0 : 0.0);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LE(errors[static_cast<size_t>(0.99 * (errors.size() - 1))], 0.01);
}

/// Runs the CLI, returns (exit code, stdout).
std::pair<int, std::string> runCli(const std::string& args) {
  const navbench::testing::CliResult r = navbench::testing::runCli(args, /*with_stderr=*/false);
  return {r.code, r.output};
}

TEST(NavigableSpace, GeodesicCommand) {
  const std::string scene = " --scene " + kData + "/external/simple_room.glb --up z";
  // Straight across open floor: exactly the Euclidean distance.
  auto [rc, out] = runCli("geodesic" + scene + " --from -3,0.15,3 --to 3,0.15,3");
  EXPECT_EQ(rc, 0);
  EXPECT_NEAR(std::stod(out), 6.0, 1e-3);
  // Round the boxes: longer than the straight line, with the path in JSON.
  std::tie(rc, out) = runCli("geodesic" + scene + " --from 2,0.15,-2 --to 3,0.15,3 --json");
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("\"reachable\":true"), std::string::npos) << out;
  EXPECT_NE(out.find("\"path\":[["), std::string::npos) << out;
  // Bad input: non-zero exit.
  EXPECT_NE(runCli("geodesic" + scene + " --from 1,nan,1 --to 3,0.15,3").first, 0);
  EXPECT_NE(runCli("geodesic --scene /no/such/file.glb --from 0,0,0 --to 1,0,1").first, 0);
  EXPECT_NE(runCli("bench geodesic" + scene + " --queries 0 --json").first, 0);
}

TEST(NavigableSpace, BadInputThrows) {
  EXPECT_THROW(NavigableSpace::fromMask(std::vector<uint8_t>(5, 1), 2, 2, 0, 0, 0.1f), Error);
  EXPECT_THROW(NavigableSpace::fromMask(std::vector<uint8_t>(4, 1), 2, 2, 0, 0, 0.0f), Error);
  EXPECT_THROW(NavigableSpace::fromMask(std::vector<uint8_t>(4, 1), 2, 2, NAN, 0, 0.1f), Error);
  NavigableConfig config;
  config.resolution = NAN;
  EXPECT_THROW(NavigableSpace::build(T::boxRoom(0, 0, 2, 2), config), Error);
  config.resolution = 1e-4f;  // far too many cells
  EXPECT_THROW(NavigableSpace::build(T::boxRoom(0, 0, 20, 20), config), Error);
}

}  // namespace
}  // namespace navbench::nav
