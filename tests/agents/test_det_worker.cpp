// The Det worker rule, branch by branch, on depth images built by hand.
#include "agents/DetWorker.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <limits>

namespace navbench::agents {
namespace {

using sim::Action;
constexpr int kW = 640, kH = 480;

/// A wall `meters` away everywhere.
cv::Mat flatDepth(float meters, int w = kW, int h = kH) { return cv::Mat(h, w, CV_32FC1, cv::Scalar(meters)); }

std::vector<Action> actions(const DetActions& d) {
  std::vector<Action> out;
  for (int i = 0; i < d.count; ++i) out.push_back(d[i]);
  return out;
}

TEST(DetWorker, CentredClickAboveTheFloorLineMovesForward) {
  EXPECT_EQ(actions(detWorkerActions({320, 200}, flatDepth(2.0f))), std::vector<Action>{Action::MoveForward});
}

TEST(DetWorker, SideClicksTurnTowardsThemThenMove) {
  const cv::Mat d = flatDepth(2.0f);
  EXPECT_EQ(actions(detWorkerActions({100, 200}, d)), (std::vector<Action>{Action::TurnLeft, Action::MoveForward}));
  EXPECT_EQ(actions(detWorkerActions({600, 200}, d)), (std::vector<Action>{Action::TurnRight, Action::MoveForward}));
}

TEST(DetWorker, TurnBandIsStrict) {
  const cv::Mat d = flatDepth(2.0f);
  // |u - 320| = 64 = W/10: inside the band, no turn; one pixel more turns.
  EXPECT_EQ(actions(detWorkerActions({256, 200}, d)), std::vector<Action>{Action::MoveForward});
  EXPECT_EQ(actions(detWorkerActions({384, 200}, d)), std::vector<Action>{Action::MoveForward});
  EXPECT_EQ(detWorkerActions({255, 200}, d)[0], Action::TurnLeft);
  EXPECT_EQ(detWorkerActions({385, 200}, d)[0], Action::TurnRight);
}

TEST(DetWorker, ClicksBelowSixTenthsOfTheHeightDoNotMove) {
  const cv::Mat d = flatDepth(2.0f);
  EXPECT_EQ(actions(detWorkerActions({320, 288}, d)), std::vector<Action>{Action::MoveForward});  // v = 0.6 H
  EXPECT_TRUE(actions(detWorkerActions({320, 289}, d)).empty());
  EXPECT_EQ(actions(detWorkerActions({10, 400}, d)), std::vector<Action>{Action::TurnLeft});
}

TEST(DetWorker, ObstacleInTheDepthWindowBlocksForward) {
  // Window: rows [144, 480), columns [192, 384).
  cv::Mat d = flatDepth(3.0f);
  d(cv::Range(144, 480), cv::Range(192, 384)).setTo(0.3f);
  EXPECT_NEAR(detWindowDepth(d), 0.3, 1e-6);
  EXPECT_TRUE(actions(detWorkerActions({320, 200}, d)).empty());
  EXPECT_EQ(actions(detWorkerActions({600, 200}, d)), std::vector<Action>{Action::TurnRight});
  // The same obstacle just outside the window (above it, or right of it) does not.
  cv::Mat above = flatDepth(3.0f);
  above(cv::Range(0, 144), cv::Range(192, 384)).setTo(0.3f);
  EXPECT_EQ(actions(detWorkerActions({320, 200}, above)), std::vector<Action>{Action::MoveForward});
  cv::Mat right = flatDepth(3.0f);
  right(cv::Range(144, 480), cv::Range(384, 640)).setTo(0.3f);
  EXPECT_EQ(actions(detWorkerActions({320, 200}, right)), std::vector<Action>{Action::MoveForward});
}

TEST(DetWorker, ClearanceIsTheWindowMeanAndStrict) {
  // Half the window at 0.25 m, half at 0.5 m: mean 0.375 m (exact in binary).
  cv::Mat d = flatDepth(5.0f);
  d(cv::Range(144, 480), cv::Range(192, 288)).setTo(0.25f);
  d(cv::Range(144, 480), cv::Range(288, 384)).setTo(0.5f);
  EXPECT_DOUBLE_EQ(detWindowDepth(d), 0.375);
  EXPECT_TRUE(actions(detWorkerActions({320, 200}, d)).empty());  // below the default 0.4 m
  DetWorkerConfig c;
  c.min_clearance = 0.375;  // equal is not above
  EXPECT_TRUE(actions(detWorkerActions({320, 200}, d, c)).empty());
  d(cv::Range(144, 480), cv::Range(288, 384)).setTo(0.53125f);  // mean 0.390625
  EXPECT_EQ(actions(detWorkerActions({320, 200}, d, c)), std::vector<Action>{Action::MoveForward});
}

TEST(DetWorker, FractionsScaleWithTheImage) {
  // The same click at 128 x 96 (a fifth of 640 x 480) gives the same actions.
  const cv::Mat small = flatDepth(2.0f, 128, 96);
  EXPECT_EQ(actions(detWorkerActions({100 / 5.0, 200 / 5.0}, small)),
            (std::vector<Action>{Action::TurnLeft, Action::MoveForward}));
  EXPECT_TRUE(actions(detWorkerActions({320 / 5.0, 300 / 5.0}, small)).empty());
}

TEST(DetWorker, BadInputIsAnError) {
  EXPECT_THROW(detWorkerActions({320, 200}, cv::Mat()), navbench::Error);
  EXPECT_THROW(detWorkerActions({320, 200}, cv::Mat(480, 640, CV_8UC1, cv::Scalar(1))), navbench::Error);
  EXPECT_THROW(detWorkerActions({std::numeric_limits<double>::quiet_NaN(), 200}, flatDepth(2.0f)), navbench::Error);
}

}  // namespace
}  // namespace navbench::agents
