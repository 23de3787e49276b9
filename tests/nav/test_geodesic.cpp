// Geodesic distance (OMPL roadmap + taut path) against hand-computed answers
// on hand-built masks and against the exact visibility-graph reference.
#include "nav/Geodesic.h"
#include "core/SeededRng.h"
#include "nav/VisibilityGraph.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>

namespace navbench::nav {
namespace {

using V = Eigen::Vector3f;

/// A mask of `cols` x `rows` cells at `res` meters whose cell (c, r) is free
/// when free_at(x_centre, z_centre) holds; origin at (0, 0).
std::shared_ptr<const NavigableSpace> maskMap(int cols, int rows, float res,
                                              const std::function<bool(float, float)>& free_at) {
  std::vector<uint8_t> mask(static_cast<size_t>(cols) * rows, 0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) mask[static_cast<size_t>(r) * cols + c] = free_at((c + 0.5f) * res, (r + 0.5f) * res);
  return NavigableSpace::fromMask(mask, cols, rows, 0.0f, 0.0f, res);
}

float straight(const V& a, const V& b) { return (a - b).norm(); }

float pathLength(const GeodesicPath& p) {
  float s = 0;
  for (size_t i = 1; i < p.points.size(); ++i) s += (p.points[i] - p.points[i - 1]).norm();
  return s;
}

TEST(Geodesic, LShapedCorridor) {
  // Legs: z in [0, 1] along x in [0, 6], and x in [5, 6] along z in [0, 6].
  auto map = maskMap(60, 60, 0.1f, [](float x, float z) { return z < 1.0f || x > 5.0f; });
  Geodesic geo(map);
  const V a(0.5f, 0, 0.5f), b(5.5f, 0, 5.5f);
  const float expected = 2.0f * std::sqrt(4.5f * 4.5f + 0.5f * 0.5f);  // bends at the inner corner (5, 1)
  const GeodesicPath p = geo.path(a, b);
  ASSERT_TRUE(p.reachable());
  EXPECT_NEAR(p.distance, expected, 0.01f * expected);
  EXPECT_GE(p.distance, straight(a, b));
  EXPECT_NEAR(pathLength(p), p.distance, 1e-4f);
  EXPECT_TRUE(p.points.front().isApprox(a, 1e-5f));
  EXPECT_TRUE(p.points.back().isApprox(b, 1e-5f));
  // The path passes the inner corner.
  bool at_corner = false;
  for (const V& q : p.points) at_corner |= (q - V(5, 0, 1)).norm() < 0.02f;
  EXPECT_TRUE(at_corner);
  VisibilityGraph exact(map);
  EXPECT_NEAR(exact.distance(a, b), expected, 1e-4f);
}

TEST(Geodesic, RoomWithPillar) {
  // 5 x 5 m room, pillar x, z in [2, 3]: the straight line is blocked.
  auto map = maskMap(50, 50, 0.1f, [](float x, float z) { return !(x > 2 && x < 3 && z > 2 && z < 3); });
  Geodesic geo(map);
  const V a(0.5f, 0, 2.5f), b(4.5f, 0, 2.5f);
  const float expected = 2.0f * std::sqrt(1.5f * 1.5f + 0.5f * 0.5f) + 1.0f;
  const float d = geo.distance(a, b);
  EXPECT_NEAR(d, expected, 0.01f * expected);
  EXPECT_GE(d, straight(a, b));
  // Unblocked pairs are the straight line.
  EXPECT_NEAR(geo.distance(V(0.5f, 0, 0.5f), V(4.5f, 0, 1.5f)), std::hypot(4.0f, 1.0f), 1e-4f);
  VisibilityGraph exact(map);
  EXPECT_NEAR(exact.distance(a, b), expected, 1e-4f);
}

TEST(Geodesic, UTurn) {
  // 6 x 4 m, a wall z in [1.9, 2.1] from x = 0 to 4.5: go round its end.
  auto map = maskMap(60, 40, 0.1f, [](float x, float z) { return !(x < 4.5f && z > 1.9f && z < 2.1f); });
  Geodesic geo(map);
  const V a(0.5f, 0, 1.0f), b(0.5f, 0, 3.0f);
  const float expected = 4.1f + 0.2f + 4.1f;  // via corners (4.5, 1.9) and (4.5, 2.1)
  const GeodesicPath p = geo.path(a, b);
  EXPECT_NEAR(p.distance, expected, 0.01f * expected);
  EXPECT_GE(p.distance, straight(a, b));
  VisibilityGraph exact(map);
  EXPECT_NEAR(exact.distance(a, b), expected, 1e-4f);
}

TEST(Geodesic, DifferentIslandsAreUnreachable) {
  // Two rooms separated by a full-height wall column x in [2.9, 3.1].
  auto map = maskMap(60, 30, 0.1f, [](float x, float) { return x < 2.9f || x > 3.1f; });
  ASSERT_EQ(map->islands().size(), 2u);
  Geodesic geo(map);
  const GeodesicPath p = geo.path(V(1, 0, 1), V(5, 0, 1));
  EXPECT_FALSE(p.reachable());
  EXPECT_TRUE(std::isinf(p.distance));
  EXPECT_TRUE(p.points.empty());
  // Far off the map (beyond max_snap_distance): unreachable too.
  EXPECT_TRUE(std::isinf(geo.distance(V(1, 0, 1), V(20, 0, 1))));
  // A different height (another level) is unreachable.
  EXPECT_TRUE(std::isinf(geo.distance(V(1, 0, 1), V(1.5f, 3.0f, 1))));
  // Same point: zero.
  EXPECT_FLOAT_EQ(geo.distance(V(1, 0, 1), V(1, 0, 1)), 0.0f);
}

TEST(Geodesic, EndpointsOffTheMapAreSnapped) {
  auto map = maskMap(40, 40, 0.1f, [](float x, float z) { return x > 0.5f && z > 0.5f; });
  Geodesic geo(map);
  // 0.1 m outside the free area: the path starts with a leg to the map.
  const V off(0.4f, 0, 2.0f), b(3.5f, 0, 2.0f);
  const GeodesicPath p = geo.path(off, b);
  ASSERT_TRUE(p.reachable());
  EXPECT_TRUE(p.points.front().isApprox(off));
  EXPECT_NEAR(p.distance, 3.1f, 1e-3f);
}

TEST(Geodesic, RejectsNonFinitePoints) {
  auto map = maskMap(10, 10, 0.1f, [](float, float) { return true; });
  Geodesic geo(map);
  EXPECT_THROW(geo.distance(V(NAN, 0, 0.5f), V(0.5f, 0, 0.5f)), Error);
  EXPECT_THROW(geo.path(V(0.5f, 0, 0.5f), V(0.5f, INFINITY, 0.5f)), Error);
}

/// A cluttered 8 x 6 m room at 5 cm: walls with doorways and random boxes and
/// disks, like furniture.
std::shared_ptr<const NavigableSpace> clutteredRoom(uint64_t seed) {
  std::mt19937_64 rng(seed);
  struct Box { float x0, z0, x1, z1; };
  struct Disk { float x, z, r; };
  std::vector<Box> boxes{{3.9f, 0.0f, 4.1f, 2.0f}, {3.9f, 2.9f, 4.1f, 6.0f}, {0.0f, 3.9f, 2.5f, 4.1f}};
  std::vector<Disk> disks;
  for (int i = 0; i < 10; ++i) {
    const float x = 0.5f + 7.0f * static_cast<float>(uniform01(rng));
    const float z = 0.5f + 5.0f * static_cast<float>(uniform01(rng));
    const float w = 0.2f + 0.8f * static_cast<float>(uniform01(rng));
    const float h = 0.2f + 0.8f * static_cast<float>(uniform01(rng));
    if (i % 3 == 0)
      disks.push_back({x, z, 0.5f * w});
    else
      boxes.push_back({x, z, x + w, z + h});
  }
  return maskMap(160, 120, 0.05f, [=](float x, float z) {
    for (const Box& b : boxes)
      if (x > b.x0 && x < b.x1 && z > b.z0 && z < b.z1) return false;
    for (const Disk& d : disks)
      if (std::hypot(x - d.x, z - d.z) < d.r) return false;
    return true;
  });
}

TEST(Geodesic, MatchesExactReferenceOnClutteredRooms) {
  std::vector<double> errors;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    auto map = clutteredRoom(seed);
    Geodesic geo(map);
    VisibilityGraph exact(map);
    std::mt19937_64 rng(100 + seed);
    const int island = map->largestIsland();
    for (int q = 0; q < 100; ++q) {
      const V a = map->sampleOnIsland(rng, island), b = map->sampleOnIsland(rng, island);
      const float d = geo.distance(a, b), ref = exact.distance(a, b);
      ASSERT_TRUE(std::isfinite(d));
      ASSERT_TRUE(std::isfinite(ref));
      EXPECT_GE(d, straight(a, b) - 1e-4f);
      EXPECT_GE(d, ref - 1e-3f) << "shorter than the exact shortest path";
      errors.push_back(ref > 0 ? d / ref - 1.0 : 0.0);
    }
  }
  std::sort(errors.begin(), errors.end());
  const double p99 = errors[static_cast<size_t>(0.99 * (errors.size() - 1))];
  EXPECT_LE(p99, 0.01);
  EXPECT_LE(errors[errors.size() / 2], 1e-4);
}

TEST(Geodesic, DeterministicAndThreadSafe) {
  auto map = clutteredRoom(7);
  Geodesic g1(map), g2(map);
  std::mt19937_64 rng(5);
  const int island = map->largestIsland();
  std::vector<std::pair<V, V>> queries;
  for (int i = 0; i < 60; ++i) queries.push_back({map->sampleOnIsland(rng, island), map->sampleOnIsland(rng, island)});
  std::vector<float> serial;
  for (const auto& [a, b] : queries) serial.push_back(g1.distance(a, b));
  EXPECT_EQ(g1.roadmapVertices(), g2.roadmapVertices());
  EXPECT_EQ(g1.roadmapEdges(), g2.roadmapEdges());
  for (size_t i = 0; i < queries.size(); ++i) EXPECT_EQ(serial[i], g2.distance(queries[i].first, queries[i].second));
  // Two threads querying one Geodesic at once get the serial answers.
  std::vector<float> t1(queries.size()), t2(queries.size());
  std::thread a([&] { for (size_t i = 0; i < queries.size(); ++i) t1[i] = g1.distance(queries[i].first, queries[i].second); });
  std::thread b([&] { for (size_t i = queries.size(); i-- > 0;) t2[i] = g1.distance(queries[i].first, queries[i].second); });
  a.join();
  b.join();
  EXPECT_EQ(t1, serial);
  EXPECT_EQ(t2, serial);
}

}  // namespace
}  // namespace navbench::nav
