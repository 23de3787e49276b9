// Grid walking distances against distances worked out by hand: open floor,
// a wall with a gap (no corner cutting), unreachable cells, and the descent.
#include "agents/GridDistance.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace navbench;

namespace {

const float kSqrt2 = std::sqrt(2.0f);

cv::Mat openGrid(int w, int h) { return cv::Mat(h, w, CV_8U, cv::Scalar(1)); }

}  // namespace

TEST(GridDistance, OpenFloorGivesOctileDistances) {
  const cv::Mat d = agents::gridDistances(openGrid(7, 7), {{3, 3}});
  EXPECT_FLOAT_EQ(d.at<float>(3, 3), 0.0f);
  EXPECT_FLOAT_EQ(d.at<float>(0, 3), 3.0f);             // (x 3, y 0): straight up
  EXPECT_NEAR(d.at<float>(4, 5), 1 + kSqrt2, 1e-5f);    // (x 5, y 4): one diagonal, one side step
  EXPECT_NEAR(d.at<float>(6, 6), 3 * kSqrt2, 1e-5f);    // the corner: three diagonals
  EXPECT_NEAR(agents::freeGridDistance({3, 3}, {5, 4}), 1 + kSqrt2, 1e-5f);
  EXPECT_NEAR(agents::freeGridDistance({0, 0}, {6, 2}), 4 + 2 * kSqrt2, 1e-5f);
}

TEST(GridDistance, AWallIsWalkedAroundWithoutCuttingItsCorners) {
  // 5 x 5, a wall at x = 2 from y = 0 to y = 3: the only way from (0, 0) to
  // (4, 0) is through (2, 4). By hand: (0,0) down to (0,3) is 3, the diagonal
  // to (1,4) sqrt2 (its side cells (1,3) and (0,4) are free), then (2,4) and
  // (3,4) one each (the diagonals there would cut the wall's end at (2,3)),
  // then back up to (4,0): sqrt2 + 3. Total 8 + 2 sqrt2.
  cv::Mat grid = openGrid(5, 5);
  for (int y = 0; y <= 3; ++y) grid.at<uint8_t>(y, 2) = 0;
  const cv::Mat d = agents::gridDistances(grid, {{0, 0}});
  EXPECT_NEAR(d.at<float>(0, 4), 8 + 2 * kSqrt2, 1e-4f);
  EXPECT_NEAR(d.at<float>(4, 2), 3 + kSqrt2 + 1, 1e-4f);
  EXPECT_TRUE(std::isinf(d.at<float>(1, 2)));  // a wall cell
  // The descent from (4, 0) walks the same path back, one neighbour a step.
  const std::vector<cv::Point> path = agents::descend(d, grid, {4, 0});
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), cv::Point(4, 0));
  EXPECT_EQ(path.back(), cv::Point(0, 0));
  float walked = 0.0f;
  for (size_t i = 1; i < path.size(); ++i) {
    const cv::Point s = path[i] - path[i - 1];
    ASSERT_LE(std::max(std::abs(s.x), std::abs(s.y)), 1);
    ASSERT_NE(grid.at<uint8_t>(path[i]), 0);
    walked += (s.x != 0 && s.y != 0) ? kSqrt2 : 1.0f;
  }
  EXPECT_NEAR(walked, 8 + 2 * kSqrt2, 1e-4f);
  EXPECT_NE(std::find(path.begin(), path.end(), cv::Point(2, 4)), path.end());
}

TEST(GridDistance, EnclosedCellsAndBlockedSourcesAreUnreachable) {
  cv::Mat grid = openGrid(6, 6);
  for (int i = 1; i <= 4; ++i) grid.at<uint8_t>(1, i) = grid.at<uint8_t>(4, i) = grid.at<uint8_t>(i, 1) =
      grid.at<uint8_t>(i, 4) = 0;  // a closed ring around (2..3, 2..3)
  const cv::Mat d = agents::gridDistances(grid, {{0, 0}});
  EXPECT_TRUE(std::isinf(d.at<float>(2, 2)));
  EXPECT_TRUE(agents::descend(d, grid, {2, 2}).empty());
  EXPECT_FLOAT_EQ(d.at<float>(0, 5), 5.0f);
  const cv::Mat none = agents::gridDistances(grid, {{1, 1}, {-3, 2}});  // blocked and outside: ignored
  EXPECT_TRUE(std::isinf(none.at<float>(0, 0)));
  // Two sources: the nearer one counts.
  const cv::Mat two = agents::gridDistances(openGrid(9, 1), {{0, 0}, {8, 0}});
  EXPECT_FLOAT_EQ(two.at<float>(0, 3), 3.0f);
  EXPECT_FLOAT_EQ(two.at<float>(0, 6), 2.0f);
}

TEST(GridDistance, BadGridsAreNamedErrors) {
  EXPECT_THROW(agents::gridDistances(cv::Mat(), {{0, 0}}), Error);
  EXPECT_THROW(agents::gridDistances(cv::Mat(3, 3, CV_32F, cv::Scalar(1)), {{0, 0}}), Error);
  EXPECT_THROW(agents::descend(cv::Mat(3, 3, CV_32F), openGrid(4, 4), {0, 0}), Error);
}

TEST(FastMarching, IsCloseToEuclideanWhereOctileIsNot) {
  // From the centre of an empty 121 x 121 grid, fast marching stays within
  // 3.5% of the Euclidean distance at 20 or more cells in every direction;
  // octile distances are 8% long at 22.5 degrees.
  const cv::Mat t = agents::fastMarching(openGrid(121, 121), {{60, 60}});
  double worst = 0.0;
  for (int y = 0; y < 121; ++y)
    for (int x = 0; x < 121; ++x) {
      const double e = std::hypot(x - 60, y - 60);
      if (e >= 20) worst = std::max(worst, std::abs(t.at<float>(y, x) / e - 1.0));
    }
  EXPECT_LT(worst, 0.035);
  EXPECT_NEAR(t.at<float>(60, 100), 40.0f, 1e-4f);  // along an axis: exact
  const float octile = agents::freeGridDistance({60, 60}, {100, 77});
  EXPECT_GT(octile / std::hypot(40.0, 17.0), 1.07);
  // Around the wall with a gap of AWallIsWalkedAroundWithoutCuttingItsCorners,
  // scaled by 10: the exact walk goes through the gap's corner (20.5, 40).
  cv::Mat grid = openGrid(50, 50);
  for (int y = 0; y < 40; ++y)
    for (int x = 20; x < 30; ++x) grid.at<uint8_t>(y, x) = 0;
  const cv::Mat w = agents::fastMarching(grid, {{5, 5}});
  const double exact = std::hypot(19.5 - 5, 40 - 5) + 10 + std::hypot(45 - 30, 40 - 5);
  EXPECT_NEAR(w.at<float>(5, 45) / exact, 1.0, 0.04);
  EXPECT_TRUE(std::isinf(w.at<float>(10, 25)));
}
