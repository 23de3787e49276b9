#include "scenes/TopDown.h"
#include "core/Error.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

using namespace navbench;

namespace {
cv::Vec3b at(const scenes::TopDownMap& m, float x, float z) {
  const cv::Point2f p = m.transform.toPixel(x, z);
  return m.rgb.at<cv::Vec3b>(static_cast<int>(p.y), static_cast<int>(p.x));
}
int brightness(const cv::Vec3b& c) { return c[0] + c[1] + c[2]; }
}  // namespace

TEST(TopDown, TransformRoundTrips) {
  scenes::TopDownTransform t{-2.0f, 3.0f, 0.05f, 100, 80};
  const cv::Point2f p = t.toPixel(0.5f, 4.0f);
  EXPECT_FLOAT_EQ(p.x, 50.0f);
  EXPECT_FLOAT_EQ(p.y, 20.0f);
  const Eigen::Vector2f w = t.toWorld(p);
  EXPECT_FLOAT_EQ(w.x(), 0.5f);
  EXPECT_FLOAT_EQ(w.y(), 4.0f);
}

TEST(TopDown, WallsDarkFloorsLightDoorwayOpen) {
  // Two rooms split by a wall at x = 0 (x in [-0.1, 0.1]) with a 0.8 m door at z = 0.
  const sim::Scene s = navbench::testing::twoRoomsWithDoor(0.8f);
  scenes::TopDownOptions opt;
  opt.meters_per_pixel = 0.02f;
  const scenes::TopDownMap m = scenes::renderTopDown(s, opt);
  EXPECT_NEAR(m.floor_y, 0.0f, 1e-4f);
  EXPECT_EQ(m.rgb.type(), CV_8UC3);
  EXPECT_NEAR(m.rgb.cols, (8.4f + 0.6f) / 0.02f, 2);
  const int floor = brightness(at(m, -2.0f, 1.0f));
  // Walls are drawn as dark outlines of their vertical faces.
  const int wall = brightness(at(m, 0.1f, 2.0f));
  const int door = brightness(at(m, 0.0f, 0.0f));
  EXPECT_GT(floor, 400);          // light floor, the ceiling above it is left out
  EXPECT_LT(wall, 200);           // the dividing wall is dark
  EXPECT_GT(door, 400);           // the doorway shows floor
  EXPECT_LT(brightness(at(m, -4.0f, 0.0f)), 200);  // outer wall's inner face
}

TEST(TopDown, ObstaclesDarkerThanFloorAndOverlaysDraw) {
  sim::Scene s = navbench::testing::boxRoom(0, 0, 4, 4);
  navbench::testing::addObstacle(s, 1.0f, 1.0f, 2.0f, 2.0f, 0.75f);
  scenes::TopDownMap m = scenes::renderTopDown(s);
  EXPECT_LT(brightness(at(m, 1.5f, 1.5f)) + 100, brightness(at(m, 3.0f, 3.0f)));
  scenes::drawPoint(m, Eigen::Vector3f(3.0f, 0, 3.0f), cv::Scalar(255, 0, 0), 5);
  EXPECT_EQ(at(m, 3.0f, 3.0f), cv::Vec3b(255, 0, 0));
  scenes::drawPolyline(m, {Eigen::Vector3f(0.5f, 0, 3.5f), Eigen::Vector3f(3.5f, 0, 3.5f)}, cv::Scalar(0, 255, 0), 3);
  EXPECT_EQ(at(m, 2.0f, 3.5f), cv::Vec3b(0, 255, 0));
  cv::Mat mask(m.rgb.size(), CV_8UC1, cv::Scalar(0));
  EXPECT_NO_THROW(scenes::blendMask(m, mask, cv::Scalar(0, 0, 255)));
  EXPECT_THROW(scenes::blendMask(m, cv::Mat(3, 3, CV_8UC1), cv::Scalar(0, 0, 255)), Error);
}

TEST(TopDown, RejectsEmptySceneAndBadResolution) {
  sim::Scene empty;
  EXPECT_THROW(scenes::renderTopDown(empty), Error);
  scenes::TopDownOptions opt;
  opt.meters_per_pixel = 0;
  EXPECT_THROW(scenes::renderTopDown(navbench::testing::boxRoom(0, 0, 1, 1), opt), Error);
}
