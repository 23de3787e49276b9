// SLING's goal estimate against known geometry: in three generated train
// homes, views from each room's free spot and the goal camera a known step
// ahead, to the left and turned; every estimate PnP accepts must be within
// 10 cm and 5 degrees (a repeated picture or a tiny cluster of matches once
// gave metres off: the goal-depth and spread checks reject them). No
// keypoints, no estimate; bad input is an error.
#include "perception/GoalPose.h"

#include "core/Error.h"
#include "scenes/HomeGenerator.h"
#include "scenes/SceneSet.h"
#include "sim/Renderer.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace navbench::perception {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr float kCameraHeight = 1.25f;

TEST(SlingGoalPose, RecoversAKnownRelativePoseFromTwoRenders) {
  const sim::CameraSpec cam;
  const PinholeCamera pinhole = pinholeFromHfov(cam.width, cam.height, cam.hfov_deg);
  perception::KeypointMatcherConfig mc;
  mc.max_features = 1024;
  const perception::KeypointMatcher matcher(mc);
  // The goal camera: 1.2 m ahead, 0.3 m to the left, turned 15 degrees left.
  const double ahead = 1.2, left = 0.3, turn = 15.0 * kDeg;
  int tried = 0, valid = 0;
  for (int h = 0; h < 3; ++h) {
    const scenes::Home home = scenes::generateHome(scenes::sceneSet("train").at(static_cast<size_t>(h)).seed);
    sim::Renderer renderer(home.scene, cam);
    for (const auto& room : home.layout.rooms) {
      for (int q = 0; q < 4; ++q) {
        sim::Pose here;
        here.position = room.free_position;
        here.yaw = static_cast<float>(q * 90.0 * kDeg);
        const Eigen::Vector3f fwd = here.forward(), right = fwd.cross(Eigen::Vector3f::UnitY()).normalized();
        const Eigen::Vector3f there =
            here.position + fwd * static_cast<float>(ahead) - right * static_cast<float>(left);
        if (!testing::clearSpot(home.layout, there.x(), there.z(), 0.35f)) continue;
        cv::Mat rgb, depth, goal_rgb, goal_depth;
        renderer.render(here.position + Eigen::Vector3f(0, kCameraHeight, 0), here.yaw, &rgb, &depth);
        renderer.render(there + Eigen::Vector3f(0, kCameraHeight, 0), here.yaw + static_cast<float>(turn), &goal_rgb,
                        &goal_depth);
        const GoalPose g =
            estimateGoalPose(matcher, matcher.describe(rgb), depth, matcher.describe(goal_rgb), goal_depth, pinhole);
        ++tried;
        if (!g.valid) {
          std::printf("%s yaw %d: %d matches, %d inliers: no estimate\n", room.name.c_str(), q * 90, g.matches,
                      g.inliers);
          continue;
        }
        ++valid;
        const double position_error = std::hypot(g.forward_m - ahead, g.left_m - left);
        std::printf("%s yaw %d: %d matches, %d inliers, ahead %.3f left %.3f (error %.3f m), heading %.2f deg\n",
                    room.name.c_str(), q * 90, g.matches, g.inliers, g.forward_m, g.left_m, position_error,
                    g.heading / kDeg);
        EXPECT_LE(position_error, 0.10) << room.name << " yaw " << q * 90;
        EXPECT_NEAR(g.heading, turn, 5.0 * kDeg) << room.name << " yaw " << q * 90;
        EXPECT_NEAR(g.distance_m, std::hypot(ahead, left), 0.10);
        EXPECT_NEAR(g.bearing, std::atan2(left, ahead), 5.0 * kDeg);
      }
    }
  }
  std::printf("%d of %d view pairs gave an estimate\n", valid, tried);
  EXPECT_GE(valid, 3) << "of " << tried;
}

TEST(SlingGoalPose, NoKeypointsNoEstimateAndBadInputIsAnError) {
  const PinholeCamera pinhole = pinholeFromHfov(640, 480, 120.0);
  EXPECT_NEAR(pinhole.f, 320.0 / std::tan(60.0 * kDeg), 1e-9);
  EXPECT_DOUBLE_EQ(pinhole.cx, 319.5);
  const perception::KeypointMatcher matcher{perception::KeypointMatcherConfig{}};
  const cv::Mat blank(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0f));
  const perception::Features f = matcher.describe(blank);
  const GoalPose g = estimateGoalPose(matcher, f, depth, f, depth, pinhole);
  EXPECT_FALSE(g.valid);
  EXPECT_EQ(g.matches, 0);
  EXPECT_THROW(estimateGoalPose(matcher, f, cv::Mat(480, 640, CV_8UC1), f, depth, pinhole), Error);
  EXPECT_THROW(estimateGoalPose(matcher, f, depth, f, depth, pinholeFromHfov(320, 240, 120.0)), Error);
  EXPECT_THROW(pinholeFromHfov(640, 480, 180.0), Error);
}

}  // namespace
}  // namespace navbench::perception
