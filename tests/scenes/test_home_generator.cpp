#include "HomeFixtures.h"
#include "scenes/HomeGenerator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <deque>
#include <set>

using namespace navbench;
using navbench::testing::testHomes;

TEST(HomeGenerator, SameSeedGivesIdenticalScene) {
  const scenes::Home a = scenes::generateHome(42, "h"), b = scenes::generateHome(42, "h");
  ASSERT_EQ(a.scene.meshes.size(), b.scene.meshes.size());
  for (size_t i = 0; i < a.scene.meshes.size(); ++i) {
    EXPECT_EQ(a.scene.meshes[i].positions, b.scene.meshes[i].positions);
    EXPECT_EQ(a.scene.meshes[i].colors, b.scene.meshes[i].colors);
    EXPECT_EQ(a.scene.meshes[i].indices, b.scene.meshes[i].indices);
  }
  ASSERT_EQ(a.scene.textures.size(), b.scene.textures.size());
  for (size_t i = 0; i < a.scene.textures.size(); ++i) EXPECT_EQ(cv::norm(a.scene.textures[i].rgb, b.scene.textures[i].rgb, cv::NORM_INF), 0);
}

TEST(HomeGenerator, DifferentSeedsGiveDifferentHomes) {
  const auto& homes = testHomes();
  std::set<std::vector<float>> plans;
  for (const auto& h : homes) {
    std::vector<float> key{h.layout.bounds.width(), h.layout.bounds.depth(), static_cast<float>(h.layout.rooms.size())};
    for (const auto& r : h.layout.rooms) key.insert(key.end(), {r.footprint.x0, r.footprint.z0, r.footprint.x1, r.footprint.z1});
    plans.insert(key);
  }
  EXPECT_EQ(plans.size(), homes.size()) << "two test homes share a floor plan";
  // Textures differ too.
  EXPECT_GT(cv::norm(homes[0].scene.textures[0].rgb, homes[1].scene.textures[0].rgb, cv::NORM_L1), 0);
}

TEST(HomeGenerator, FloorPlanMeetsTheSpec) {
  std::set<scenes::RoomKind> kinds;
  int with_loops = 0;
  for (const auto& h : testHomes()) {
    const auto& l = h.layout;
    SCOPED_TRACE(h.scene.name);
    EXPECT_GE(l.floorArea(), 40.0f);
    EXPECT_LE(l.floorArea(), 200.0f);
    EXPECT_GE(l.rooms.size(), 3u);
    EXPECT_LE(l.rooms.size(), 10u);
    EXPECT_GE(l.wall_height, 2.5f);
    EXPECT_LE(l.wall_height, 3.0f);
    for (const auto& d : l.doors) {
      EXPECT_GE(d.width, 0.8f - 1e-4f);
      EXPECT_LE(d.width, 1.2f + 1e-4f);
      EXPECT_NEAR(std::max(d.opening.width(), d.opening.depth()), d.width, 1e-3f);
    }
    for (const auto& r : l.rooms) kinds.insert(r.kind);
    // Every room reachable through doors (BFS on the door graph).
    const auto g = l.doorGraph();
    std::vector<bool> seen(l.rooms.size(), false);
    std::deque<int> q{0};
    seen[0] = true;
    while (!q.empty()) {
      const int r = q.front();
      q.pop_front();
      for (int n : g[static_cast<size_t>(r)])
        if (!seen[static_cast<size_t>(n)]) { seen[static_cast<size_t>(n)] = true; q.push_back(n); }
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), true), static_cast<long>(l.rooms.size()));
    with_loops += l.hasLoop();
    // Frame: floor at y = 0, ceiling at the wall height.
    const sim::Aabb b = h.scene.bounds();
    EXPECT_FLOAT_EQ(b.min.y(), 0.0f);
    EXPECT_FLOAT_EQ(b.max.y(), l.wall_height);
  }
  EXPECT_EQ(kinds.size(), 5u) << "the test set should hold every room kind";
  EXPECT_GE(with_loops, 4) << "some layouts must have loops";
}

TEST(HomeGenerator, FurnitureLeavesCorridorsAndDoorsClear) {
  int long_paths = 0;
  for (const auto& h : testHomes()) {
    const auto& l = h.layout;
    SCOPED_TRACE(h.scene.name);
    EXPECT_GE(l.obstacles.size(), l.rooms.size());
    for (const auto& o : l.obstacles) {
      const auto& f = l.rooms[static_cast<size_t>(o.room)].footprint;
      EXPECT_TRUE(o.footprint.x0 >= f.x0 - 1e-3f && o.footprint.x1 <= f.x1 + 1e-3f && o.footprint.z0 >= f.z0 - 1e-3f &&
                  o.footprint.z1 <= f.z1 + 1e-3f)
          << o.kind << " leaves its room";
      for (const auto& d : l.doors) {
        const scenes::FloorRect apron{d.opening.x0 - 0.5f, d.opening.z0 - 0.5f, d.opening.x1 + 0.5f, d.opening.z1 + 0.5f};
        EXPECT_FALSE(o.footprint.overlaps(apron) && (o.footprint.overlaps(d.opening))) << o.kind << " blocks a door";
      }
    }
    // An agent of radius 0.1 m (plus 5 cm) can walk between the free
    // positions of all rooms, and the home holds long walks.
    const navbench::testing::PlanGrid grid(l, 0.05f, 0.15f);
    const cv::Mat d = grid.distancesFrom(l.rooms[0].free_position);
    float longest = 0;
    for (const auto& r : l.rooms) {
      ASSERT_TRUE(grid.free(r.free_position)) << r.name;
      const float g = d.at<float>(grid.cellOf(r.free_position));
      EXPECT_GE(g, 0.0f) << r.name << " is not reachable from " << l.rooms[0].name;
    }
    for (const auto& a : l.rooms) {
      const cv::Mat da = grid.distancesFrom(a.free_position);
      for (const auto& b : l.rooms) longest = std::max(longest, da.at<float>(grid.cellOf(b.free_position)));
    }
    long_paths += longest >= 10.0f;
  }
  EXPECT_GE(long_paths, 10) << "most homes need walks of 10+ m";
}

TEST(HomeGenerator, GeometryIsLeanAndGroupedByRoom) {
  for (const auto& h : testHomes()) {
    SCOPED_TRACE(h.scene.name);
    EXPECT_LT(h.scene.triangleCount(), 8000u);
    EXPECT_LE(h.scene.textures.size(), 20u);
    for (const auto& t : h.scene.textures) EXPECT_LE(t.rgb.cols, 256);
    for (const auto& m : h.scene.meshes) {
      // "room/material": every mesh lies within its room (door reveals reach 0.1 m past it).
      const std::string room = m.name.substr(0, m.name.find('/'));
      const auto it = std::find_if(h.layout.rooms.begin(), h.layout.rooms.end(), [&](const auto& r) { return r.name == room; });
      ASSERT_NE(it, h.layout.rooms.end()) << m.name;
      const sim::Aabb b = m.bounds();
      EXPECT_GE(b.min.x(), it->footprint.x0 - 0.11f) << m.name;
      EXPECT_LE(b.max.x(), it->footprint.x1 + 0.11f) << m.name;
      EXPECT_GE(b.min.z(), it->footprint.z0 - 0.11f) << m.name;
      EXPECT_LE(b.max.z(), it->footprint.z1 + 0.11f) << m.name;
      // No faces looking down below the door lintels: box bottoms are never seen.
      for (size_t t = 0; t < m.indices.size(); t += 3) {
        const auto& p0 = m.positions[m.indices[t]];
        const Eigen::Vector3f n = (m.positions[m.indices[t + 1]] - p0).cross(m.positions[m.indices[t + 2]] - p0);
        if (n.y() < -0.5f * n.norm()) {
          EXPECT_GE(p0.y(), 2.0f) << m.name << " has a bottom face at y = " << p0.y();
        }
      }
    }
  }
}

TEST(HomeGenerator, LightingDiffersByRoom) {
  const auto& h = testHomes()[2];
  std::set<std::vector<int>> floor_light;
  for (const auto& m : h.scene.meshes) {
    if (m.name.find("/floor") == std::string::npos || m.name.find(h.layout.rooms[0].name + "/") == 0) continue;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (const auto& c : m.colors) mean += c;
    mean /= static_cast<float>(m.colors.size());
    EXPECT_GT(mean.minCoeff(), 0.2f) << m.name << " is too dark";
    floor_light.insert({static_cast<int>(mean.x() * 100), static_cast<int>(mean.y() * 100), static_cast<int>(mean.z() * 100)});
  }
  EXPECT_GE(floor_light.size(), h.layout.rooms.size() / 2);
  // Light falls off: within one floor the vertex colours are not uniform.
  const auto& m = h.scene.meshes[0];
  float lo = 9, hi = 0;
  for (const auto& c : m.colors) { lo = std::min(lo, c.sum()); hi = std::max(hi, c.sum()); }
  EXPECT_GT(hi - lo, 0.05f);
}
