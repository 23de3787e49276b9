// Renderer tests against hand-built rooms whose geometry is known exactly.
//
// Golden image: tests/data/golden/box_room_160x120.png. To regenerate it after
// an intended change of the renderer's look, run
//   NAVBENCH_UPDATE_GOLDEN=1 ./test_renderer --gtest_filter='*Golden*'
// and commit the new PNG.
#include "core/Error.h"
#include "sim/ImageIO.h"
#include "sim/Renderer.h"
#include "sim/Simulator.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <thread>
#include <vector>

namespace navbench::sim {
namespace {

using navbench::testing::addObstacle;
using navbench::testing::boxRoom;

constexpr int kW = 160;
constexpr int kH = 120;

CameraSpec smallCamera() {
  CameraSpec c;
  c.width = kW;
  c.height = kH;
  return c;
}

/// Camera-frame ray through the centre of pixel (col, row), scaled so its
/// forward component is 1: (x right, y up) per unit of z-depth.
Eigen::Vector2f pixelRay(const CameraSpec& c, int col, int row) {
  const float tan_h = std::tan(degToRad(c.hfov_deg) * 0.5f);
  const float tan_v = tan_h * static_cast<float>(c.height) / static_cast<float>(c.width);
  return {tan_h * (2.0f * (col + 0.5f) / c.width - 1.0f),
          -tan_v * (2.0f * (row + 0.5f) / c.height - 1.0f)};
}

/// Room x in [-4, 4], z in [-3, 3], height 2.5; a 0.4 m pillar at x in
/// [-0.2, 0.2], z in [-2.2, -1.8] straight ahead of the origin. The side
/// walls are at least 4 / tan(60 deg) = 2.3 m away in z-depth from the origin.
Scene roomWithPillar() {
  Scene s = boxRoom(-4, -3, 4, 3, 2.5f);
  addObstacle(s, -0.2f, -2.2f, 0.2f, -1.8f, 2.5f);
  return s;
}

/// Mean column of the pixels in `row` nearer than `closer_than` meters.
double nearColumnCentroid(const cv::Mat& depth, int row, float closer_than) {
  double sum = 0.0;
  int n = 0;
  for (int c = 0; c < depth.cols; ++c) {
    const float d = depth.at<float>(row, c);
    if (d > 0.0f && d < closer_than) {
      sum += c;
      ++n;
    }
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

TEST(Renderer, ReportsBackendAndOutputFormats) {
  const Scene scene = boxRoom(-2, -3, 2, 3);
  Renderer r(scene, smallCamera());
  EXPECT_NE(r.backendInfo().find("EGL"), std::string::npos) << r.backendInfo();
  cv::Mat rgb, depth;
  r.render({0, 1.25f, 0}, 0.0f, &rgb, &depth);
  EXPECT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(depth.type(), CV_32FC1);
  EXPECT_EQ(rgb.cols, kW);
  EXPECT_EQ(rgb.rows, kH);
  EXPECT_EQ(depth.size(), rgb.size());
  // Reusing the buffers keeps them (no reallocation).
  const uchar* rgb_data = rgb.data;
  const uchar* depth_data = depth.data;
  r.render({0, 1.25f, 0}, 0.5f, &rgb, &depth);
  EXPECT_EQ(rgb.data, rgb_data);
  EXPECT_EQ(depth.data, depth_data);
  EXPECT_GT(r.lastStats().triangles_drawn, 0u);
  EXPECT_LE(r.lastStats().triangles_drawn, scene.triangleCount());
}

TEST(Renderer, CentreDepthMatchesWallDistance) {
  const Scene scene = boxRoom(-2, -3, 2, 3);
  Renderer r(scene, smallCamera());
  cv::Mat depth;
  // The north wall's inner face is at z = -3; facing it (yaw 0 looks along -Z).
  for (float z : {0.0f, 1.5f, -2.0f}) {
    r.render({0.3f, 1.25f, z}, 0.0f, nullptr, &depth);
    EXPECT_NEAR(depth.at<float>(kH / 2, kW / 2), 3.0f + z, 0.01f) << "eye z " << z;
  }
  // Facing east (yaw -90 deg turns right, towards +X): the east wall is at x = 2.
  r.render({-1.0f, 1.25f, 0.0f}, degToRad(-90.0f), nullptr, &depth);
  EXPECT_NEAR(depth.at<float>(kH / 2, kW / 2), 3.0f, 0.01f);
  // Facing south (+Z): the south wall is at z = 3.
  r.render({0.0f, 1.25f, 1.0f}, degToRad(180.0f), nullptr, &depth);
  EXPECT_NEAR(depth.at<float>(kH / 2, kW / 2), 2.0f, 0.01f);
}

TEST(Renderer, OffCentreDepthIsZDepthNotRange) {
  const CameraSpec cam = smallCamera();
  const Scene scene = boxRoom(-2, -3, 2, 3);
  Renderer r(scene, cam);
  cv::Mat depth;
  r.render({0, 1.25f, 0}, 0.0f, nullptr, &depth);

  // A pixel on the north wall away from the centre: z-depth stays 3 m (the
  // Euclidean range would be longer).
  {
    const int col = kW / 2 + 20, row = kH / 2 - 15;
    const Eigen::Vector2f ray = pixelRay(cam, col, row);
    ASSERT_LT(std::abs(ray.x()) * 3.0f, 2.0f);  // still on the north wall
    EXPECT_NEAR(depth.at<float>(row, col), 3.0f, 0.01f);
  }
  // Near the right edge the ray meets the east wall x = 2 first: z = 2 / ray.x.
  {
    const int col = kW - 4, row = kH / 2;
    const Eigen::Vector2f ray = pixelRay(cam, col, row);
    const float expected = 2.0f / ray.x();
    ASSERT_LT(expected, 3.0f);
    EXPECT_NEAR(depth.at<float>(row, col), expected, 0.01f);
  }
  // Bottom rows see the floor 1.25 m below the eye: z = 1.25 / -ray.y.
  {
    const int col = kW / 3, row = kH - 3;
    const Eigen::Vector2f ray = pixelRay(cam, col, row);
    const float expected = 1.25f / -ray.y();
    ASSERT_LT(std::abs(ray.x()) * expected, 2.0f);
    EXPECT_NEAR(depth.at<float>(row, col), expected, 0.01f);
  }
  // Top rows see the ceiling 1.25 m above: the image is not upside down.
  {
    const int col = kW / 2, row = 2;
    const Eigen::Vector2f ray = pixelRay(cam, col, row);
    EXPECT_NEAR(depth.at<float>(row, col), 1.25f / ray.y(), 0.01f);
  }
}

TEST(Renderer, NothingHitGivesZeroDepthAndBlack) {
  const Scene scene = boxRoom(-2, -3, 2, 3);
  Renderer r(scene, smallCamera());
  cv::Mat rgb, depth;
  // Outside the room, south of it, looking further south (+Z): empty space.
  r.render({0, 1.25f, 10.0f}, degToRad(180.0f), &rgb, &depth);
  EXPECT_EQ(cv::countNonZero(depth), 0);
  EXPECT_EQ(cv::countNonZero(rgb.reshape(1)), 0);
  EXPECT_EQ(r.lastStats().triangles_drawn, 0u);  // the room was culled
}

TEST(Renderer, RgbIsNeitherBlankNorUniform) {
  const Scene scene = roomWithPillar();
  Renderer r(scene, smallCamera());
  cv::Mat rgb;
  r.render({0.5f, 1.25f, 1.0f}, 0.3f, &rgb, nullptr);
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  EXPECT_GT(mean[0], 20.0);
  EXPECT_GT(stddev[0], 15.0);
  // No pixel is background: the room is closed.
  cv::Mat channel_max;
  cv::Mat channels[3];
  cv::split(rgb, channels);
  channel_max = cv::max(cv::max(channels[0], channels[1]), channels[2]);
  EXPECT_EQ(cv::countNonZero(channel_max), kW * kH);
}

TEST(Renderer, ColourIsTextureTimesBaseTimesVertexColour) {
  // One wall quad facing +Z at z = -2 in front of the camera, no texture.
  auto wall = [](bool with_colors, int material) {
    Scene s;
    s.name = "wall";
    s.materials.push_back({"tint", Eigen::Vector3f(1.0f, 0.5f, 0.25f), -1});
    Mesh m;
    m.material = material;
    m.positions = {{-5, -5, -2}, {5, -5, -2}, {5, 5, -2}, {-5, 5, -2}};
    m.indices = {0, 1, 2, 0, 2, 3};
    if (with_colors) m.colors.assign(4, Eigen::Vector3f(0.5f, 1.0f, 1.0f));
    s.meshes.push_back(m);
    return s;
  };
  cv::Mat rgb;
  {
    Renderer r(wall(false, -1), smallCamera());  // no material, no colours: white
    r.render({0, 0, 0}, 0.0f, &rgb, nullptr);
    EXPECT_EQ(rgb.at<cv::Vec3b>(kH / 2, kW / 2), cv::Vec3b(255, 255, 255));
  }
  {
    Renderer r(wall(true, 0), smallCamera());
    r.render({0, 0, 0}, 0.0f, &rgb, nullptr);
    const cv::Vec3b px = rgb.at<cv::Vec3b>(kH / 2, kW / 2);  // RGB order
    EXPECT_NEAR(px[0], 128, 2);  // 0.5 * 1.0
    EXPECT_NEAR(px[1], 128, 2);  // 1.0 * 0.5
    EXPECT_NEAR(px[2], 64, 2);   // 1.0 * 0.25
  }
}

TEST(Renderer, LeftTurnMovesContentRight) {
  const CameraSpec cam = smallCamera();
  const Scene scene = roomWithPillar();
  Renderer r(scene, cam);
  cv::Mat depth;
  const Eigen::Vector3f eye(0, 1.25f, 0);
  // Only the pillar is nearer than 2 m in z-depth (its front face is 1.8 m
  // ahead; walls are at least 2.3 m, and still 2 m after the turn).
  r.render(eye, 0.0f, nullptr, &depth);
  const double straight = nearColumnCentroid(depth, kH / 2, 2.0f);
  EXPECT_NEAR(straight, kW / 2.0 - 0.5, 1.0);

  const float turn = degToRad(15.0f);
  r.render(eye, turn, nullptr, &depth);  // TURN_LEFT increases yaw
  const double left = nearColumnCentroid(depth, kH / 2, 2.0f);
  // The pillar now lies 15 degrees to the right of the optical axis.
  const float tan_h = std::tan(degToRad(cam.hfov_deg) * 0.5f);
  const double expected = (std::tan(turn) / tan_h + 1.0) * kW / 2.0 - 0.5;
  EXPECT_GT(left, straight + 5.0);
  EXPECT_NEAR(left, expected, 2.0);
}

TEST(Renderer, FrustumCullingSplitsLargeMeshes) {
  // One big floor mesh (40 x 40 m, 2 triangles per square meter): an imported
  // scan looks like this. Looking along it from one edge most chunks are
  // behind the camera or outside the view.
  Scene s;
  s.name = "big_floor";
  Mesh m;
  const int n = 40;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) m.positions.emplace_back(i - 20.0f, 0.0f, j - 20.0f);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const uint32_t a = static_cast<uint32_t>(i * (n + 1) + j), b = a + 1,
                     c = a + static_cast<uint32_t>(n + 1), d = c + 1;
      // Counter-clockwise seen from above (+Y).
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  }
  s.meshes.push_back(m);
  Renderer r(s, smallCamera());
  cv::Mat depth;
  r.render({0, 1.25f, 0}, 0.0f, nullptr, &depth);
  const size_t drawn = r.lastStats().triangles_drawn;
  EXPECT_GT(drawn, 0u);
  EXPECT_LT(drawn, s.triangleCount() * 3 / 4);
  // What is drawn is still complete: the floor is hit everywhere from 5.5 m
  // (row kH/2 + 10) down to the camera's feet, also at the image's sides.
  for (int row = kH / 2 + 10; row < kH; ++row) {
    for (int col = 0; col < kW; ++col) ASSERT_GT(depth.at<float>(row, col), 0.0f) << row << "," << col;
  }
}

TEST(Renderer, MatchesGoldenImage) {
  const std::string golden = std::string(NAVBENCH_TEST_DATA) + "/golden/box_room_160x120.png";
  const Scene scene = roomWithPillar();
  Renderer r(scene, smallCamera());
  cv::Mat rgb;
  r.render({1.2f, 1.25f, 2.0f}, degToRad(20.0f), &rgb, nullptr);
  if (const char* update = std::getenv("NAVBENCH_UPDATE_GOLDEN"); update && std::string(update) == "1") {
    std::filesystem::create_directories(std::filesystem::path(golden).parent_path());
    writePng(golden, rgb);
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden))
      << golden << " is missing; regenerate it with NAVBENCH_UPDATE_GOLDEN=1";
  const cv::Mat expected = readRgb(golden);
  ASSERT_EQ(expected.size(), rgb.size());
  cv::Mat diff;
  cv::absdiff(expected, rgb, diff);
  const double mean_abs = cv::mean(diff.reshape(1))[0];
  // Loose enough for another llvmpipe/GPU's rounding and filtering, tight
  // enough to catch a flipped, shifted or untextured frame.
  EXPECT_LT(mean_abs, 3.0) << "mean abs difference to " << golden;
}

TEST(Renderer, ThreadsWithOwnContextsRenderIdenticalFrames) {
  const Scene scene = roomWithPillar();
  const std::vector<std::pair<Eigen::Vector3f, float>> poses = {
      {{0, 1.25f, 0}, 0.0f}, {{1.0f, 1.25f, 2.0f}, 1.0f}, {{-1.5f, 1.25f, -1.0f}, -2.0f}};
  constexpr int kThreads = 3;
  std::vector<std::vector<cv::Mat>> rgbs(kThreads), depths(kThreads);
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      try {
        Renderer r(scene, smallCamera());
        for (int repeat = 0; repeat < 5; ++repeat) {
          for (const auto& [eye, yaw] : poses) {
            cv::Mat rgb, depth;
            r.render(eye, yaw, &rgb, &depth);
            if (repeat == 4) {
              rgbs[t].push_back(rgb);
              depths[t].push_back(depth);
            }
          }
        }
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) ASSERT_EQ(errors[t], "") << "thread " << t;
  for (int t = 1; t < kThreads; ++t) {
    for (size_t p = 0; p < poses.size(); ++p) {
      EXPECT_EQ(cv::norm(rgbs[0][p], rgbs[t][p], cv::NORM_INF), 0.0) << "thread " << t << " pose " << p;
      EXPECT_EQ(cv::norm(depths[0][p], depths[t][p], cv::NORM_INF), 0.0) << "thread " << t << " pose " << p;
    }
  }
  // And the frames are not trivially equal: the poses differ.
  EXPECT_GT(cv::norm(rgbs[0][0], rgbs[0][1], cv::NORM_L1), 0.0);
}

TEST(Renderer, TwoRenderersOnOneThreadStaySeparate) {
  const Scene scene = boxRoom(-2, -3, 2, 3);
  CameraSpec wide = smallCamera();
  CameraSpec narrow = smallCamera();
  narrow.width = 64;
  narrow.height = 64;
  narrow.hfov_deg = 60.0f;
  Renderer a(scene, wide);
  Renderer b(scene, narrow);
  cv::Mat da, db;
  for (int i = 0; i < 2; ++i) {
    a.render({0, 1.25f, 0}, 0.0f, nullptr, &da);
    b.render({0, 1.25f, 1.0f}, 0.0f, nullptr, &db);
    ASSERT_EQ(da.size(), cv::Size(kW, kH));
    ASSERT_EQ(db.size(), cv::Size(64, 64));
    EXPECT_NEAR(da.at<float>(kH / 2, kW / 2), 3.0f, 0.01f);
    EXPECT_NEAR(db.at<float>(32, 32), 4.0f, 0.01f);
  }
}

TEST(Renderer, BadInputThrows) {
  const Scene scene = boxRoom(-2, -3, 2, 3);
  Renderer r(scene, smallCamera());
  cv::Mat rgb, depth;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(r.render({nan, 1.25f, 0}, 0.0f, &rgb, &depth), navbench::Error);
  EXPECT_THROW(r.render({0, 1.25f, 0}, nan, &rgb, &depth), navbench::Error);
  EXPECT_THROW(r.render({0, std::numeric_limits<float>::infinity(), 0}, 0.0f, &rgb, &depth),
               navbench::Error);
  // Still usable afterwards.
  r.render({0, 1.25f, 0}, 0.0f, &rgb, &depth);
  EXPECT_NEAR(depth.at<float>(kH / 2, kW / 2), 3.0f, 0.01f);

  CameraSpec bad = smallCamera();
  bad.width = 0;
  EXPECT_THROW(Renderer(scene, bad), navbench::Error);
  bad = smallCamera();
  bad.hfov_deg = 180.0f;
  EXPECT_THROW(Renderer(scene, bad), navbench::Error);
  bad = smallCamera();
  bad.near_m = 0.0f;
  EXPECT_THROW(Renderer(scene, bad), navbench::Error);

  Scene broken = scene;
  broken.meshes[1].positions[0].x() = nan;
  try {
    Renderer rb(broken, smallCamera());
    FAIL() << "a NaN vertex must be rejected";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("walls"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace navbench::sim

namespace navbench::sim {

// Agents declare the sensors they read; the simulator renders only those.
TEST(SimulatorSensors, RendersOnlyEnabledSensors) {
  auto scene = testing::share(testing::boxRoom(-2, -3, 2, 3));
  auto collision = std::make_shared<const CollisionWorld>(*scene);
  Pose pose;  // centre of the room, facing the north wall 3 m away
  SimulatorConfig depth_only;
  depth_only.camera.width = 32;
  depth_only.camera.height = 24;
  depth_only.rgb = false;
  Simulator sim(scene, collision, depth_only);
  const Observation& obs = sim.reset(pose);
  EXPECT_TRUE(obs.rgb.empty());
  ASSERT_FALSE(obs.depth.empty());
  EXPECT_NEAR(obs.depth.at<float>(12, 16), 3.0f, 0.05f);

  SimulatorConfig blind = depth_only;
  blind.depth = false;
  Simulator blind_sim(scene, collision, blind);
  EXPECT_EQ(blind_sim.renderer(), nullptr);  // no EGL context at all
  const Observation& b = blind_sim.reset(pose);
  EXPECT_TRUE(b.rgb.empty() && b.depth.empty());
  blind_sim.step(Action::MoveForward);
  EXPECT_NEAR(blind_sim.pose().position.z(), -0.25f, 1e-4f);  // motion still simulated
}

}  // namespace navbench::sim

namespace navbench::sim {

// Simulators of one scene sharing a renderer (an evaluator's batch) see what
// each would see with its own: each frame is compared with a third
// simulator's, bit for bit, and with the known distances; one simulator's
// frame leaves the other's buffers alone.
TEST(SimulatorSensors, SimulatorsSharingARendererSeeTheirOwnViews) {
  auto scene = testing::share(roomWithPillar());
  auto collision = std::make_shared<const CollisionWorld>(*scene);
  SimulatorConfig config;
  config.camera = smallCamera();
  Simulator a(scene, collision, config);
  Simulator b(scene, collision, config, a.sharedRenderer());
  Simulator own(scene, collision, config);
  ASSERT_EQ(a.renderer(), b.renderer());
  ASSERT_NE(a.renderer(), own.renderer());
  Pose pa;  // the origin facing the pillar, its face 1.8 m ahead
  Pose pb;
  pb.yaw = static_cast<float>(M_PI);  // the origin facing the south wall, 3 m away
  const Observation& oa = a.reset(pa);
  const Observation& ob = b.reset(pb);
  EXPECT_NEAR(oa.depth.at<float>(kH / 2, kW / 2), 1.8f, 0.01f);  // b's frame did not overwrite a's
  EXPECT_NEAR(ob.depth.at<float>(kH / 2, kW / 2), 3.0f, 0.01f);
  const auto same = [&](const Observation& o, const Pose& p) {
    const Observation& ref = own.reset(p);
    EXPECT_EQ(cv::norm(o.rgb, ref.rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(o.depth, ref.depth, cv::NORM_INF), 0.0);
  };
  same(oa, pa);
  same(ob, pb);
  b.step(Action::TurnLeft);
  a.step(Action::TurnRight);
  same(b.step(Action::TurnLeft), b.pose());
  // On the optical axis (between the two middle columns, where 1/depth is
  // affine across a plane) the wall, 30 degrees off square, is 3 / cos 30 m.
  const float axis = 2.0f / (1.0f / ob.depth.at<float>(kH / 2, kW / 2 - 1) + 1.0f / ob.depth.at<float>(kH / 2, kW / 2));
  EXPECT_NEAR(axis, 3.0f / std::cos(degToRad(30.0f)), 0.005f);
  same(oa, a.pose());

  SimulatorConfig other = config;
  other.camera.width = 64;
  EXPECT_THROW(Simulator(scene, collision, other, a.sharedRenderer()), navbench::Error);
}

}  // namespace navbench::sim
