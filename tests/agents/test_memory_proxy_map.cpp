// The memory proxy map's three variants on hand-placed points: values against
// the formulas, disc areas against pi r^2 and the two-circle lens, WayNet's
// view against the canvas.
#include "agents/feudalnav/MemoryProxyMap.h"

#include "core/Error.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace navbench::feudalnav {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 101 x 81 canvas at 10 px per unit: the origin is pixel (50, 40).
MemoryProxyMapConfig small(MpmVariant variant) {
  MemoryProxyMapConfig c;
  c.variant = variant;
  c.width = 101;
  c.height = 81;
  c.pixels_per_unit = 10.0;
  c.sigma_px = 3.0;
  c.truncate_sigmas = 3.0;
  c.disc_radius_px = 8.0;
  c.cluster_radius_px = 6.0;
  c.cluster_growth_px = 2.0;
  c.cluster_max_radius_px = 20.0;
  return c;
}

// The location of pixel centre (col, row) on the small canvas.
Eigen::Vector2f at(int col, int row) { return {static_cast<float>(col - 50) / 10.0f, static_cast<float>(40 - row) / 10.0f}; }

int nonZero(const cv::Mat& canvas) { return cv::countNonZero(canvas); }

cv::Vec3b inferno(int level) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(level)), bgr;
  cv::applyColorMap(one, bgr, cv::COLORMAP_INFERNO);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {c[2], c[1], c[0]};
}

TEST(MemoryProxyMap, HeatValueIsTheSumOfGaussiansFromTheAddedPoints) {
  MemoryProxyMap map(small(MpmVariant::Heat));
  const std::vector<Eigen::Vector2f> points{{0.0f, 0.0f}, {0.43f, 0.12f}, {-0.23f, 0.31f}};
  for (const auto& p : points) EXPECT_TRUE(map.add(p));
  // One pixel right of the first point, by hand: exp(-1 / 18) = 0.9460 from
  // it; the others are (3.3, 1.2) and (3.3, 3.1) px away: exp(-12.33 / 18) =
  // 0.5041 and exp(-20.5 / 18) = 0.3202.
  const double hand = std::exp(-1.0 / 18.0) + std::exp(-(3.3 * 3.3 + 1.2 * 1.2) / 18.0) + std::exp(-(3.3 * 3.3 + 3.1 * 3.1) / 18.0);
  EXPECT_NEAR(map.value(at(51, 40)), hand, 1e-5);
  EXPECT_NEAR(hand, 0.9460 + 0.5041 + 0.3202, 1e-3);
  // Every pixel centre in a patch: the sum over points within the 9 px window.
  for (int row = 30; row <= 50; row += 2)
    for (int col = 40; col <= 62; col += 2) {
      double sum = 0.0;
      for (const auto& p : points) {
        const double r = 10.0 * (at(col, row) - p).cast<double>().norm();
        if (r <= 9.0) sum += std::exp(-r * r / 18.0);
      }
      EXPECT_NEAR(map.value(at(col, row)), sum, 1e-5) << "pixel " << col << "," << row;
    }
  // Between pixel centres the bilinear value stays close to the formula.
  const Eigen::Vector2f between{0.035f, -0.061f};
  double sum = 0.0;
  for (const auto& p : points) {
    const double r = 10.0 * (between - p).cast<double>().norm();
    sum += std::exp(-r * r / 18.0);
  }
  EXPECT_NEAR(map.value(between), sum, 0.03);
  // Beyond the window (3 sigma) nothing.
  EXPECT_EQ(map.value(at(50, 40 + 20)), 0.0f);
}

TEST(MemoryProxyMap, HeatAccumulates) {
  MemoryProxyMap map(small(MpmVariant::Heat));
  map.add({0.2f, 0.1f});
  const float once = map.value(at(52, 39));
  map.add({0.2f, 0.1f});
  EXPECT_NEAR(map.value(at(52, 39)), 2.0f * once, 1e-6);
  EXPECT_NEAR(once, 1.0f, 1e-6);  // the point sits on that pixel centre
}

TEST(MemoryProxyMap, ClusterDiscsGrowByTheGrowthPerVisitAndStayOne) {
  MemoryProxyMap map(small(MpmVariant::Clusters));
  const Eigen::Vector2f centre{0.0f, 0.0f};
  double radius = 6.0;
  int previous = 0;
  for (int visit = 1; visit <= 4; ++visit) {
    // Later visits of cluster 0 come from elsewhere: the disc stays at the centre.
    const Eigen::Vector2f seen = visit == 1 ? centre : Eigen::Vector2f(2.5f, 2.5f);
    EXPECT_TRUE(map.add(seen, 0));
    radius += 2.0;
    const int count = nonZero(map.canvas());
    EXPECT_NEAR(count, kPi * radius * radius, kPi * radius) << "visit " << visit;
    EXPECT_GT(count, previous);
    previous = count;
    EXPECT_EQ(map.visits(0), visit);
    EXPECT_EQ(map.value(centre), 1.0f);
    EXPECT_EQ(map.value({2.5f, 2.5f}), 0.0f) << "no second disc at the revisit's own location";
  }
  EXPECT_EQ(map.clusters(), 1);
  // A new centre adds its own first-visit disc (radius 8).
  EXPECT_TRUE(map.add({-3.0f, -2.0f}, 1));
  EXPECT_NEAR(nonZero(map.canvas()) - previous, kPi * 64.0, kPi * 8.0);
  EXPECT_EQ(map.clusters(), 2);
  // Binary: only 0 and 1.
  cv::Mat ones = map.canvas() == 1.0f, zeros = map.canvas() == 0.0f;
  EXPECT_EQ(cv::countNonZero(ones) + cv::countNonZero(zeros), 101 * 81);
  // The radius stops at the cap (20 px) however often the centre is seen.
  for (int i = 0; i < 50; ++i) map.add(centre, 0);
  MemoryProxyMap capped(small(MpmVariant::Clusters));
  capped.add(centre, 0);
  for (int i = 0; i < 50; ++i) capped.add(centre, 0);
  EXPECT_NEAR(nonZero(capped.canvas()), kPi * 400.0, kPi * 20.0);
  // Ids: the next one opens a centre; skipping ids or -1 is refused.
  EXPECT_THROW(map.add(centre, 3), Error);
  EXPECT_THROW(map.add(centre, -1), Error);
  EXPECT_THROW(map.visits(2), Error);
}

TEST(MemoryProxyMap, AllDrawsTheUnionOfFixedDiscs) {
  MemoryProxyMap map(small(MpmVariant::All));
  map.add({0.0f, 0.0f});
  map.add({0.5f, 0.0f});  // 5 px apart, radius 8: overlapping discs
  const double r = 8.0, d = 5.0;
  const double lens = 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
  const double union_area = 2.0 * kPi * r * r - lens;
  const int count = nonZero(map.canvas());
  EXPECT_NEAR(count, union_area, 2.0 * kPi * r);
  // Binary, not additive: the same point again changes nothing.
  map.add({0.0f, 0.0f});
  EXPECT_EQ(nonZero(map.canvas()), count);
  double max_value = 0.0;
  cv::minMaxLoc(map.canvas(), nullptr, &max_value);
  EXPECT_EQ(max_value, 1.0);
  cv::Mat ones = map.canvas() == 1.0f;
  EXPECT_EQ(cv::countNonZero(ones), count);
}

TEST(MemoryProxyMap, CropIsCentredOnTheLocation) {
  MemoryProxyMap map(small(MpmVariant::Heat));
  const Eigen::Vector2f here = at(63, 31);
  map.add(here);
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{32, 24}, {33, 25}}) {
    const cv::Mat view = map.crop(here, w, h);
    ASSERT_EQ(view.type(), CV_8UC3);
    ASSERT_EQ(view.cols, w);
    ASSERT_EQ(view.rows, h);
    // The peak, 1 - e^-1 of saturation = level 161, sits on the centre pixel.
    EXPECT_EQ(view.at<cv::Vec3b>(h / 2, w / 2), inferno(161)) << w << "x" << h;
    cv::Mat grey;
    cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
    cv::Point peak;
    cv::minMaxLoc(grey, nullptr, nullptr, nullptr, &peak);
    EXPECT_EQ(peak, cv::Point(w / 2, h / 2));
  }
  // Centred 0.5 units (5 px) right and 0.3 (3 px) up of the point, the point
  // appears 5 px left of and 3 px below the centre.
  const cv::Mat shifted = map.crop(here + Eigen::Vector2f(0.5f, 0.3f), 32, 24);
  EXPECT_EQ(shifted.at<cv::Vec3b>(12 + 3, 16 - 5), inferno(161));
  // A view centred off the map is black where the canvas is not.
  map.add(at(98, 2));
  const cv::Mat edge = map.crop(at(100, 0), 20, 20);  // canvas pixel (100, 0) at view (10, 10)
  EXPECT_EQ(edge.at<cv::Vec3b>(12, 8), inferno(161)) << "the canvas part is copied";
  EXPECT_EQ(cv::countNonZero(edge.reshape(1)(cv::Rect(0, 0, 3 * 20, 10))), 0) << "rows above the canvas";
  EXPECT_EQ(cv::countNonZero(edge.reshape(1)(cv::Rect(3 * 11, 0, 3 * 9, 20))), 0) << "columns right of the canvas";
  const cv::Mat far = map.crop({1e6f, -1e6f}, 16, 16);
  EXPECT_EQ(cv::countNonZero(far.reshape(1)), 0);
  cv::Mat reused = map.crop(here, 32, 24);
  const uchar* buffer = reused.data;
  map.crop(here, 32, 24, reused);
  EXPECT_EQ(reused.data, buffer) << "same size, same buffer";
  EXPECT_THROW(map.crop(here, 0, 24), Error);
  EXPECT_THROW(map.crop({std::nanf(""), 0.0f}, 8, 8), Error);
}

TEST(MemoryProxyMap, CropViewEqualsTheCropWithoutACopyOnTheCanvas) {
  MemoryProxyMap map(small(MpmVariant::Heat));
  map.add(at(63, 31));
  map.add(at(98, 2));
  cv::Mat scratch;
  // Inside (a header into the canvas: scratch untouched), at the edge, off
  // the canvas in part, and far off; odd and even sizes.
  for (const Eigen::Vector2f& centre : {at(63, 31), at(16, 12), at(100, 0), Eigen::Vector2f(1e6f, -1e6f)})
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{32, 24}, {33, 25}}) {
      scratch.release();
      const cv::Mat view = map.cropView(centre, w, h, scratch);
      const cv::Mat copy = map.crop(centre, w, h);
      ASSERT_EQ(view.size(), copy.size());
      EXPECT_EQ(cv::norm(view, copy, cv::NORM_INF), 0.0) << centre.transpose() << " " << w << "x" << h;
      EXPECT_EQ(scratch.empty(), view.data != scratch.data);
    }
  EXPECT_TRUE(map.cropView(at(63, 31), 32, 24, scratch).isSubmatrix()) << "wholly on the canvas: no copy";
  EXPECT_THROW(map.cropView(at(63, 31), 0, 24, scratch), Error);
  EXPECT_THROW(map.cropView({std::nanf(""), 0.0f}, 8, 8, scratch), Error);
}

TEST(MemoryProxyMap, PointsOffTheCanvasAreClippedAndCounted) {
  MemoryProxyMap map(small(MpmVariant::Heat));
  // Just past the right edge (column 101.5): its window's left part lands.
  EXPECT_FALSE(map.add({5.15f, 0.0f}));
  EXPECT_GT(map.value(at(100, 40)), 0.0f);
  EXPECT_EQ(map.outside(), 1);
  // Far away: nothing drawn.
  const int drawn = nonZero(map.canvas());
  EXPECT_FALSE(map.add({1e30f, -1e30f}));
  EXPECT_FALSE(map.add({-7.0f, 0.0f}));
  EXPECT_EQ(nonZero(map.canvas()), drawn);
  EXPECT_EQ(map.outside(), 3);
  EXPECT_EQ(map.observations(), 3);
  EXPECT_EQ(map.value({1e30f, 0.0f}), 0.0f);
  EXPECT_THROW(map.add({std::nanf(""), 0.0f}), Error);
  EXPECT_THROW(map.add({0.0f, INFINITY}), Error);
  // The same for discs and cluster centres.
  MemoryProxyMap discs(small(MpmVariant::All));
  EXPECT_FALSE(discs.add({-5.3f, 4.3f}));  // just past the top-left corner
  EXPECT_GT(nonZero(discs.canvas()), 0);
  MemoryProxyMap clusters(small(MpmVariant::Clusters));
  EXPECT_FALSE(clusters.add({0.0f, 100.0f}, 0));
  EXPECT_FALSE(clusters.add({0.0f, 0.0f}, 0)) << "a revisit is drawn at the (off-canvas) centre";
  EXPECT_EQ(nonZero(clusters.canvas()), 0);
}

TEST(MemoryProxyMap, ResetClearsEverything) {
  MemoryProxyMap map(small(MpmVariant::Clusters));
  map.add({0.0f, 0.0f}, 0);
  map.add({1.0f, 0.0f}, 1);
  map.add({9.0f, 0.0f}, 1);
  const uchar* buffer = map.canvas().data;
  map.reset();
  EXPECT_EQ(nonZero(map.canvas()), 0);
  EXPECT_EQ(cv::countNonZero(map.crop({0.0f, 0.0f}, 101, 81).reshape(1)), 0);
  EXPECT_EQ(map.clusters(), 0);
  EXPECT_EQ(map.observations(), 0);
  EXPECT_EQ(map.canvas().data, buffer);
  EXPECT_TRUE(map.add({0.0f, 0.0f}, 0));
}

TEST(MemoryProxyMap, PictureIsTheRenderedCanvas) {
  MemoryProxyMap map(small(MpmVariant::All));
  map.add({-2.0f, 1.0f});
  const cv::Mat picture = map.picture();
  EXPECT_EQ(picture.type(), CV_8UC3);
  EXPECT_EQ(picture.size(), cv::Size(101, 81));
  EXPECT_EQ(picture.at<cv::Vec3b>(30, 30), inferno(255));  // the disc's centre
  EXPECT_EQ(picture.at<cv::Vec3b>(70, 90), cv::Vec3b(0, 0, 0));
}

TEST(MemoryProxyMap, RejectsBadConfigNamingTheField) {
  auto message = [](MemoryProxyMapConfig c) {
    try {
      MemoryProxyMap map(c);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MemoryProxyMapConfig c;
  c.sigma_px = 0.0;
  EXPECT_NE(message(c).find("sigma_px = 0"), std::string::npos);
  c = {};
  c.width = 0;
  EXPECT_NE(message(c).find("width = 0"), std::string::npos);
  c = {};
  c.pixels_per_unit = std::nan("");
  EXPECT_NE(message(c).find("pixels_per_unit"), std::string::npos);
  c = {};
  c.cluster_max_radius_px = 1.0;
  EXPECT_NE(message(c).find("cluster_max_radius_px = 1"), std::string::npos);
  EXPECT_EQ(message({}), "no error");
}

TEST(MemoryProxyMap, VariantNames) {
  for (MpmVariant v : {MpmVariant::Heat, MpmVariant::Clusters, MpmVariant::All})
    EXPECT_EQ(parseMpmVariant(mpmVariantName(v)), v);
  try {
    parseMpmVariant("X");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"X\""), std::string::npos);
  }
}

}  // namespace
}  // namespace navbench::feudalnav

namespace navbench::feudalnav {
namespace {

TEST(MemoryProxyMap, WindowsHoldExactlyThePixelsWithinReach) {
  // Every pixel of the canvas against the distance test, for windows whose
  // centres are fractional and hang over the edges.
  const std::vector<Eigen::Vector2f> points{{0.013f, -0.027f}, {4.87f, 3.91f}, {-5.2f, 0.5f}, {1.25f, -4.25f}};
  for (const MpmVariant variant : {MpmVariant::Heat, MpmVariant::All}) {
    const MemoryProxyMapConfig c = small(variant);
    const double reach = variant == MpmVariant::Heat ? c.truncate_sigmas * c.sigma_px : c.disc_radius_px;
    for (const auto& p : points) {
      MemoryProxyMap map(c);
      map.add(p);
      const Eigen::Vector2f q = map.toPixel(p);
      for (int row = 0; row < c.height; ++row)
        for (int col = 0; col < c.width; ++col) {
          const double dx = col - static_cast<double>(q.x()), dy = row - static_cast<double>(q.y());
          ASSERT_EQ(map.canvas().at<float>(row, col) > 0.0f, dx * dx + dy * dy <= reach * reach)
              << mpmVariantName(variant) << " pixel " << col << "," << row;
        }
    }
  }
}

TEST(MemoryProxyMap, ViewsStayCurrentThroughUpdatesAndResets) {
  // The rendered canvas is kept beside M; after any mix of updates, partly
  // off-canvas ones and resets, every pixel of a whole-canvas view must be
  // the colour of M there, computed afresh from the formula.
  cv::Mat levels(1, 256, CV_8UC1), palette;
  for (int i = 0; i < 256; ++i) levels.at<uchar>(0, i) = static_cast<uchar>(i);
  cv::applyColorMap(levels, palette, cv::COLORMAP_INFERNO);
  for (const MpmVariant variant : {MpmVariant::Heat, MpmVariant::Clusters, MpmVariant::All}) {
    MemoryProxyMapConfig c = small(variant);
    c.saturation = 2.3;
    MemoryProxyMap map(c);
    for (int round = 0; round < 2; ++round) {
      for (int k = 0; k < 12; ++k) {
        const Eigen::Vector2f p{-5.5f + 0.9f * static_cast<float>(k), 0.37f * static_cast<float>((k * 7) % 9) - 1.5f};
        map.add(p, variant == MpmVariant::Clusters ? (k % 4 == 0 ? map.clusters() : map.clusters() - 1) : -1);
      }
      const cv::Mat view = map.crop(at(c.width / 2, c.height / 2), c.width, c.height);
      for (int row = 0; row < c.height; ++row)
        for (int col = 0; col < c.width; ++col) {
          const float m = map.canvas().at<float>(row, col);
          const int level = variant == MpmVariant::Heat
                                ? std::clamp(static_cast<int>(std::lround(255.0 * (1.0 - std::exp(-m / c.saturation)))), 0, 255)
                                : (m > 0.5f ? 255 : 0);
          const cv::Vec3b bgr = palette.at<cv::Vec3b>(0, level);
          const cv::Vec3b want = level == 0 ? cv::Vec3b(0, 0, 0) : cv::Vec3b(bgr[2], bgr[1], bgr[0]);
          ASSERT_EQ(view.at<cv::Vec3b>(row, col), want) << mpmVariantName(variant) << " round " << round << " pixel " << col << "," << row;
        }
      map.reset();
      EXPECT_EQ(cv::countNonZero(map.crop({0.0f, 0.0f}, c.width, c.height).reshape(1)), 0);
    }
  }
}

TEST(MemoryProxyMap, HeatColoursFollowTheFormulaAtEveryPixel) {
  // The renderer looks levels up by thresholds; the formula, evaluated
  // directly, must give the same level for every value the canvas holds.
  MemoryProxyMapConfig c;
  c.width = c.height = 256;
  c.sigma_px = 20.0;
  c.saturation = 3.7;
  MemoryProxyMap map(c);
  for (int k = 0; k < 9; ++k) map.add({0.1f * static_cast<float>(k % 3), -0.07f * static_cast<float>(k)});
  cv::Mat levels(1, 256, CV_8UC1), palette;
  for (int i = 0; i < 256; ++i) levels.at<uchar>(0, i) = static_cast<uchar>(i);
  cv::applyColorMap(levels, palette, cv::COLORMAP_INFERNO);
  const cv::Mat view = map.crop({0.0f, 0.0f}, c.width, c.height);  // the whole canvas, unmarked
  int checked = 0;
  for (int r = 0; r < c.height; r += 3)
    for (int col = 0; col < c.width; col += 3) {
      const float m = map.canvas().at<float>(r, col);
      if (m == 0.0f) continue;
      const int level = std::clamp(static_cast<int>(std::lround(255.0 * (1.0 - std::exp(-m / c.saturation)))), 0, 255);
      const cv::Vec3b bgr = palette.at<cv::Vec3b>(0, level);
      const cv::Vec3b want = level == 0 ? cv::Vec3b(0, 0, 0) : cv::Vec3b(bgr[2], bgr[1], bgr[0]);
      ASSERT_EQ(view.at<cv::Vec3b>(r, col), want) << "value " << m << " at " << r << "," << col;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace navbench::feudalnav
