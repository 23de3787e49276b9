// The exact free space and the geodesic on it, against answers computed by
// hand (tangent lines and arcs round grown corners) and against the
// independent 1 cm raster reference on a generated home.
#include "nav/FreeSpace.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "nav/RasterReference.h"
#include "nav/VisibilityGraph.h"
#include "scenes/HomeGenerator.h"
#include "scenes/SceneSet.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace navbench::nav {
namespace {

using V = Eigen::Vector3f;
using V2 = Eigen::Vector2d;
namespace T = navbench::testing;
constexpr double kR = 0.1;  // agent radius

/// Length from A to the point at angle `exit` (radians) on the circle (C, r),
/// for a path that leaves A on a tangent and wraps the circle clockwise in
/// (x, z) until `exit`: tangent length plus arc.
double wrapTo(const V2& a, const V2& c, double r, double exit) {
  const V2 d = a - c;
  const double dist = d.norm();
  const double theta = std::atan2(d.y(), d.x()) - std::acos(r / dist);
  double arc = std::fmod(theta - exit, 2 * M_PI);
  if (arc < 0) arc += 2 * M_PI;
  return std::sqrt(dist * dist - r * r) + r * arc;
}

TEST(FreeSpace, SliceTriangleClipsToTheBand) {
  // A vertical wall triangle from y = 0 to 2 along x: a segment in (x, z).
  const auto wall = sliceTriangle(V(0, 0, 1), V(2, 0, 1), V(0, 2, 1), 0.2f, 1.5f);
  ASSERT_GE(wall.size(), 3u);
  double lo = 1e9, hi = -1e9;
  for (const auto& p : wall) {
    EXPECT_NEAR(p.y(), 1.0, 1e-9);
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
  }
  EXPECT_NEAR(lo, 0.0, 1e-6);
  EXPECT_NEAR(hi, 1.8, 1e-6);  // the hypotenuse x = 2 - y at y = 0.2
  EXPECT_TRUE(sliceTriangle(V(0, 1.6f, 0), V(1, 1.7f, 0), V(0, 1.8f, 1), 0.2f, 1.5f).empty());
}

TEST(FreeSpace, BoxRoomRegionIsTheRoomShrunkByTheRadius) {
  const sim::Scene scene = T::boxRoom(0, 0, 4, 3);
  auto space = NavigableSpace::build(scene);
  ASSERT_EQ(space->regions().size(), 1u);
  const FreeRegion& r = space->regions()[0];
  EXPECT_TRUE(r.exact);
  ASSERT_EQ(r.rings.size(), 1u);
  // A rectangle [0.1, 3.9] x [0.1, 2.9] (the wall faces' rounded corners are
  // concave for the agent: the free region keeps sharp corners).
  EXPECT_NEAR(ringArea(r.rings[0]), 3.8 * 2.8, 1e-3);
  double min_x = 1e9, max_x = -1e9;
  for (const auto& p : r.rings[0]) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
  }
  EXPECT_NEAR(min_x, 0.1, 1e-4);
  EXPECT_NEAR(max_x, 3.9, 1e-4);
  // Straight along the wall at exactly the radius is a valid walk.
  Geodesic geo(space);
  EXPECT_NEAR(geo.distance(V(0.1f, 0, 0.1f), V(3.9f, 0, 0.1f)), 3.8f, 1e-4f);
}

TEST(FreeSpace, LCorridorMatchesTangentsAndArc) {
  // A 4 x 4 room with a 3 x 3 block in one corner leaves an L corridor 1 m
  // wide; the walk wraps the block's inner corner (1, 1) grown by r.
  sim::Scene scene = T::boxRoom(0, 0, 4, 4);
  T::addObstacle(scene, 1, 1, 4, 4, 2.0f);
  auto space = NavigableSpace::build(scene);
  Geodesic geo(space);
  const V2 c(1, 1);
  // Symmetric about the diagonal: each half ends at the circle's 225 degree point.
  const double expected = 2 * wrapTo(V2(3.5, 0.5), c, kR, 1.25 * M_PI);
  const float d = geo.distance(V(3.5f, 0, 0.5f), V(0.5f, 0, 3.5f));
  EXPECT_NEAR(d, expected, 1e-3 * expected);
  EXPECT_GE(d, expected - 1e-5);  // the 32-gon circumscribes the disc: never shorter
  EXPECT_NEAR(VisibilityGraph(space).distance(V(3.5f, 0, 0.5f), V(0.5f, 0, 3.5f)), d, 1e-4f);
}

TEST(FreeSpace, PillarAndDoorJambsMatchHandComputedWalks) {
  sim::Scene pillar = T::boxRoom(0, 0, 5, 5);
  T::addObstacle(pillar, 2, 2, 3, 3, 2.0f);
  Geodesic geo(NavigableSpace::build(pillar));
  // Over the pillar's top side: wrap (2, 3), straight 1 m, wrap (3, 3).
  const double around = 2 * wrapTo(V2(1, 2.5), V2(2, 3), kR, 0.5 * M_PI) + 1.0;
  EXPECT_NEAR(geo.distance(V(1, 0, 2.5f), V(4, 0, 2.5f)), around, 1e-3 * around);

  // Door 0.9 m wide in a wall 0.2 m thick: round both jamb corners.
  Geodesic door(NavigableSpace::build(T::twoRoomsWithDoor(0.9f)));
  const double through = 2 * wrapTo(V2(-2, -2), V2(-0.1, -0.45), kR, 0.5 * M_PI) + 0.2;
  EXPECT_NEAR(door.distance(V(-2, 0, -2), V(2, 0, -2)), through, 1e-3 * through);
}

TEST(FreeSpace, PassagesTwoRadiiPlusOneCentimetreStayOpen) {
  // 0.21 m: too narrow for the conservative grid (no cell fits), wide enough
  // for the agent (1 cm to spare): one region over two grid islands.
  auto open = NavigableSpace::build(T::twoRoomsWithDoor(0.21f));
  EXPECT_EQ(open->islands().size(), 2u);
  EXPECT_EQ(open->regionOfIsland(0), open->regionOfIsland(1));
  Geodesic geo(open);
  EXPECT_NEAR(geo.distance(V(-2, 0, 0), V(2, 0, 0)), 4.0f, 1e-3f);
  EXPECT_NEAR(geo.distance(V(-2, 0, 1), V(2, 0, 1)), 2 * std::hypot(1.9f, 1.0f) + 0.2f, 2e-3f);
  // 0.19 m: closed.
  auto closed = NavigableSpace::build(T::twoRoomsWithDoor(0.19f));
  EXPECT_NE(closed->regionOfIsland(0), closed->regionOfIsland(1));
  EXPECT_TRUE(std::isinf(Geodesic(closed).distance(V(-2, 0, 0), V(2, 0, 0))));
}

TEST(FreeSpace, PointsByTheWallNeedNoSnapLeg) {
  // 0.11 m from the wall: inside the exact region though on no grid cell.
  auto space = NavigableSpace::build(T::boxRoom(0, 0, 4, 3));
  EXPECT_FALSE(space->isNavigable(V(0.11f, 0, 1.5f)));
  Geodesic geo(space);
  EXPECT_NEAR(geo.distance(V(0.11f, 0, 1.5f), V(3.89f, 0, 1.5f)), 3.78f, 1e-4f);
}

TEST(FreeSpace, SavedMapKeepsRegions) {
  auto space = NavigableSpace::build(T::twoRoomsWithDoor(0.21f));
  const std::string path = ::testing::TempDir() + "/free_space.navmap";
  space->save(path);
  auto back = NavigableSpace::load(path);
  ASSERT_EQ(back->regions().size(), space->regions().size());
  EXPECT_EQ(back->regionOfIsland(1), space->regionOfIsland(1));
  EXPECT_NEAR(Geodesic(back).distance(V(-2, 0, 0), V(2, 0, 0)), 4.0f, 1e-3f);
}

TEST(FreeSpace, GeneratedHomeAgreesWithIndependentRasterReference) {
  const scenes::SceneSetEntry entry = scenes::sceneSet("test").at(0);
  const sim::Scene scene = scenes::generateHome(entry.seed, entry.name).scene;
  auto space = NavigableSpace::build(scene);
  Geodesic geo(space);
  const float floor_y = space->levels()[space->islands()[space->largestIsland()].level].height;
  const RasterReference reference(scene, space->config().agent, floor_y, 0.01f);
  std::mt19937_64 rng(7);
  std::vector<double> errors;
  for (int i = 0; i < 12; ++i) {
    const V a = space->sampleOnIsland(rng, space->largestIsland());
    const V b = space->sampleOnIsland(rng, space->largestIsland());
    const float g = geo.distance(a, b), r = reference.distance(a, b);
    ASSERT_TRUE(std::isfinite(g) && std::isfinite(r)) << i;
    if (r < 0.5f) continue;
    errors.push_back(g / r - 1.0);
  }
  ASSERT_GE(errors.size(), 8u);
  std::vector<double> abs_errors;
  for (double e : errors) abs_errors.push_back(std::fabs(e));
  std::sort(abs_errors.begin(), abs_errors.end());
  EXPECT_LE(abs_errors[abs_errors.size() / 2], 0.002);
  EXPECT_LE(abs_errors.back(), 0.01);
  EXPECT_GE(*std::min_element(errors.begin(), errors.end()), -0.005);
}

}  // namespace
}  // namespace navbench::nav
