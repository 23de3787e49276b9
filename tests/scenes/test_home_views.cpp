// Generated homes seen through the renderer: typical 320x240 views hold
// enough texture for keypoint matching (ORB >= 150 keypoints).
#include "HomeFixtures.h"
#include "sim/Renderer.h"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

using namespace navbench;

TEST(HomeViews, TypicalViewsHaveOrbKeypoints) {
  auto orb = cv::ORB::create(1000);
  sim::CameraSpec cam;
  cam.width = 320;
  cam.height = 240;
  std::vector<size_t> counts;
  for (size_t h = 0; h < 3; ++h) {
    const scenes::Home& home = navbench::testing::testHomes()[h];
    sim::Renderer renderer(home.scene, cam);
    cv::Mat rgb, grey;
    for (const auto& room : home.layout.rooms) {
      for (float yaw : {0.0f, 1.5708f, 3.1416f, 4.7124f}) {
        renderer.render(room.free_position + Eigen::Vector3f(0, 1.25f, 0), yaw, &rgb, nullptr);
        ASSERT_EQ(rgb.size(), cv::Size(320, 240));
        cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
        cv::Scalar mean, stddev;
        cv::meanStdDev(grey, mean, stddev);
        EXPECT_GT(stddev[0], 10.0) << home.scene.name << " " << room.name << " yaw " << yaw << ": view is nearly uniform";
        std::vector<cv::KeyPoint> kp;
        orb->detect(grey, kp);
        counts.push_back(kp.size());
      }
    }
  }
  std::sort(counts.begin(), counts.end());
  const size_t median = counts[counts.size() / 2];
  const size_t p25 = counts[counts.size() / 4];
  std::printf("ORB keypoints over %zu views: min %zu, p25 %zu, median %zu, max %zu\n", counts.size(), counts.front(), p25, median,
              counts.back());
  EXPECT_GE(median, 150u);
  EXPECT_GE(p25, 150u) << "at least three quarters of the views must be feature-rich";
}
