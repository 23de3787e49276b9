// The BC baselines' torch-free parts against hand-computed answers: the
// metric map of a box room (a wall at a known distance, an obstacle on the
// right side, the map carried along as the agent moves), the inflection
// weights of a known action sequence, and a shortest-path walk through a
// doorway that ends on the goal with STOP and reads back from its file.
#include "agents/bc/BcConfig.h"
#include "agents/bc/MetricMap.h"
#include "core/Error.h"
#include "demos/ShortestPathDemos.h"
#include "demos/Trajectory.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "sim/CollisionWorld.h"
#include "sim/Renderer.h"
#include "sim/Simulator.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include <unistd.h>

namespace navbench::bc {
namespace {

constexpr float kCameraHeight = 1.25f;

cv::Mat depthAt(sim::Renderer& r, const sim::Pose& p) {
  cv::Mat depth;
  r.render(p.position + Eigen::Vector3f(0, kCameraHeight, 0), p.yaw, nullptr, &depth);
  return depth.clone();
}

/// Meters ahead of the agent of the first occupied cell up the map's centre
/// column (-1 when none).
float firstOccupiedAhead(const std::vector<uint8_t>& ego, const MetricMapConfig& c) {
  const int n = c.size, col = n / 2;
  for (int r = n / 2 - 1; r >= 0; --r)
    if (ego[static_cast<size_t>(r * n + col)] == kOccupied) return (0.5f * n - r - 0.5f) * c.cell_m;
  return -1.0f;
}

TEST(MetricMap, AWallAtAKnownDistanceAndFreeFloorBeforeIt) {
  // Box room x, z in [-3, 3]; the agent at the centre facing -z: the wall is 3 m ahead.
  const sim::Scene scene = testing::boxRoom(-3, -3, 3, 3);
  sim::Renderer renderer(scene, sim::CameraSpec{});
  MetricMapConfig c;
  MetricMap map(c);
  sim::Pose p;
  p.position = Eigen::Vector3f(0, 0, 0);
  p.yaw = 0.0f;
  map.add(depthAt(renderer, p), p);
  std::vector<uint8_t> ego(static_cast<size_t>(c.size * c.size));
  map.egocentric(p, ego.data());
  EXPECT_NEAR(firstOccupiedAhead(ego, c), 3.0f, 0.08f);
  const int n = c.size;
  for (float ahead : {1.5f, 2.0f, 2.5f, 2.8f}) {
    const int r = static_cast<int>(0.5f * n - ahead / c.cell_m - 0.5f);
    EXPECT_EQ(ego[static_cast<size_t>(r * n + n / 2)], kFree) << ahead << " m ahead";
  }
  // Beyond the wall, and behind the agent, nothing was seen.
  EXPECT_EQ(ego[static_cast<size_t>(static_cast<int>(0.5f * n - 3.5f / c.cell_m) * n + n / 2)], kUnknown);
  EXPECT_EQ(ego[static_cast<size_t>((n / 2 + 20) * n + n / 2)], kUnknown);
  // The allocentric grid agrees: the wall's cell at z = -3.0 (just inside), free at z = -2.
  EXPECT_EQ(map.at(0.0f, -2.0f), kFree);

  // Carried along: one meter forward, nothing new added, the wall is 2 m ahead.
  sim::Pose moved = p;
  moved.position += p.forward();
  map.egocentric(moved, ego.data());
  EXPECT_NEAR(firstOccupiedAhead(ego, c), 2.0f, 0.08f);
  // Turned 90 degrees left: the wall that was ahead is now on the map's right, 3 m out.
  sim::Pose turned = p;
  turned.yaw = static_cast<float>(M_PI / 2);
  map.egocentric(turned, ego.data());
  int right = -1;
  for (int col = n / 2; col < n; ++col)
    if (ego[static_cast<size_t>((n / 2) * n + col)] == kOccupied) {
      right = col;
      break;
    }
  ASSERT_GE(right, 0);
  EXPECT_NEAR((right + 0.5f - 0.5f * n) * c.cell_m, 3.0f, 0.08f);
}

TEST(MetricMap, AnObstacleOnTheRightLandsOnTheRight) {
  sim::Scene scene = testing::boxRoom(-4, -4, 4, 4);
  sim::Pose p;
  p.position = Eigen::Vector3f(0, 0, 0);
  p.yaw = 0.4f;  // not axis-aligned
  const Eigen::Vector3f fwd = p.forward(), right = fwd.cross(Eigen::Vector3f::UnitY()).normalized();
  const Eigen::Vector3f centre = p.position + 2.0f * fwd + 1.0f * right;
  testing::addObstacle(scene, centre.x() - 0.2f, centre.z() - 0.2f, centre.x() + 0.2f, centre.z() + 0.2f, 1.0f);
  sim::Renderer renderer(scene, sim::CameraSpec{});
  MetricMapConfig c;
  MetricMap map(c);
  map.add(depthAt(renderer, p), p);
  std::vector<uint8_t> ego(static_cast<size_t>(c.size * c.size));
  map.egocentric(p, ego.data());
  const int n = c.size;
  auto occupied = [&](int col0, int col1) {
    int count = 0;
    for (int r = n / 2 - 48; r <= n / 2 - 30; ++r)  // 1.5-2.4 m ahead
      for (int col = col0; col <= col1; ++col) count += ego[static_cast<size_t>(r * n + col)] == kOccupied;
    return count;
  };
  EXPECT_GT(occupied(n / 2 + 14, n / 2 + 26), 5);  // 0.7-1.3 m right
  EXPECT_EQ(occupied(n / 2 - 26, n / 2 - 14), 0);  // its mirror on the left is clear
}

TEST(MetricMap, BadInputIsAnError) {
  MetricMap map;
  sim::Pose p;
  EXPECT_THROW(map.add(cv::Mat(), p), Error);
  EXPECT_THROW(map.add(cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)), p), Error);
  p.yaw = std::nanf("");
  EXPECT_THROW(map.add(cv::Mat(120, 160, CV_32FC1, cv::Scalar(1.0f)), p), Error);
}

TEST(BcConfig, InflectionWeightsMarkEveryChangeOfAction) {
  const std::vector<float> w = inflectionWeights({kForward, kForward, kLeft, kLeft, kForward, kStop}, 3.0f);
  const std::vector<float> expected = {3, 1, 3, 1, 3, 3};
  EXPECT_EQ(w, expected);
  EXPECT_EQ(parseBcKind("bc_metric_map"), BcKind::MetricMap);
  EXPECT_THROW(parseBcKind("bc_lstm"), Error);
  EXPECT_THROW(bcPreset("huge", BcKind::Gru), Error);
}

TEST(ShortestPathDemos, AWalkThroughADoorEndsOnTheGoalWithStopAndReadsBack) {
  auto scene = std::make_shared<const sim::Scene>(testing::twoRoomsWithDoor(1.2f));
  auto collision = std::make_shared<const sim::CollisionWorld>(*scene);
  const nav::Geodesic geodesic(nav::NavigableSpace::build(*scene));
  episodes::Episode e;
  e.scene_id = "two_rooms.glb";
  e.episode_id = "7";
  sim::Pose start, goal;
  start.position = Eigen::Vector3f(-2.5f, 0, -1.5f);
  goal.position = Eigen::Vector3f(2.5f, 0, 1.5f);
  goal.yaw = 1.0f;
  e.start = episodes::StoredPose::fromPose(start);
  e.goal = episodes::StoredPose::fromPose(goal);
  e.length_shortest = geodesic.distance(start.position, goal.position);
  e.path_type = PathType::Curved;
  e.difficulty = Difficulty::Medium;
  sim::SimulatorConfig motion;
  motion.render = false;
  sim::Simulator sim(scene, collision, motion);
  const demos::Trajectory t = demos::walkEpisode(sim, geodesic, e);
  ASSERT_GE(t.decisions.size(), 2u);
  EXPECT_EQ(t.decisions.back().actions[0], sim::Action::Stop);
  int forward = 0;
  for (size_t i = 0; i + 1 < t.decisions.size(); ++i) {
    ASSERT_EQ(t.decisions[i].actions.count, 1);
    EXPECT_NE(t.decisions[i].actions[0], sim::Action::Stop) << "STOP only at the end";
    forward += t.decisions[i].actions[0] == sim::Action::MoveForward;
  }
  // Forward steps of 0.25 m cover the geodesic (a few more where the body slides past the door frame).
  EXPECT_GE(forward * 0.25, e.length_shortest - 0.25);
  EXPECT_LE(forward * 0.25, e.length_shortest * 1.15 + 0.5);
  EXPECT_LT((t.decisions.back().pose.position - goal.position).norm(), 0.15f);
  EXPECT_EQ(t.goal->split, "curved_medium");

  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("navbench_sp_" + std::to_string(::getpid()) + ".json");
  demos::writeTrajectory(file.string(), t);
  const demos::Trajectory back = demos::readTrajectory(file.string());
  EXPECT_EQ(back.kind, demos::TrajectoryKind::ShortestPath);
  ASSERT_TRUE(back.goal.has_value());
  EXPECT_EQ(back.goal->episode_id, "7");
  EXPECT_FLOAT_EQ(back.goal->pose.yaw, 1.0f);
  EXPECT_DOUBLE_EQ(back.goal->length_shortest, e.length_shortest);
  ASSERT_EQ(back.decisions.size(), t.decisions.size());
  EXPECT_EQ(back.decisions.back().actions[0], sim::Action::Stop);

  // A shortest-path file without its goal is refused, naming the file.
  std::ofstream(file) << R"({"kind":"shortest_path","scene_id":"a.glb","scene_hash":"0","seed":0,"coverage":0,"decisions":[]})";
  try {
    demos::readTrajectory(file.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("needs a goal"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find(file.string()), std::string::npos) << err.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace navbench::bc
