// areaResize against cv::resize(INTER_AREA), bit for bit: dense noise,
// mostly black images (zero rows, zero runs and isolated pixels, as the
// memory proxy map's view is), the map view's 640x480 -> 96x72, ratios
// integral in one axis only, and the sizes it hands to cv::resize.
#include "agents/feudalnav/AreaResize.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace navbench::feudalnav {
namespace {

/// Noise of 0..255, or (sparse) mostly zero: the top third black, then
/// three pixels in four, then a blob.
cv::Mat picture(cv::RNG& rng, int w, int h, int type, bool sparse) {
  cv::Mat img(h, w, type);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  if (sparse) {
    cv::Mat mask(h, w, CV_8UC1);
    rng.fill(mask, cv::RNG::UNIFORM, 0, 4);
    img.setTo(0, mask > 0);
    img.rowRange(0, h / 3).setTo(0);
    cv::circle(img, {w / 2, h / 2}, std::max(1, h / 8), cv::Scalar::all(200), -1);
  }
  return img;
}

void expectSame(const cv::Mat& src, cv::Size size) {
  cv::Mat want, got;
  cv::resize(src, want, size, 0, 0, cv::INTER_AREA);
  areaResize(src, size, got);
  ASSERT_EQ(got.size(), want.size());
  ASSERT_EQ(got.type(), want.type());
  EXPECT_EQ(cv::norm(want, got, cv::NORM_INF), 0.0)
      << src.cols << "x" << src.rows << " (" << src.channels() << " channels) -> " << size.width << "x" << size.height;
}

TEST(AreaResize, EqualsOpenCvBitForBit) {
  cv::RNG rng(7);
  for (const bool sparse : {false, true})
    for (const int type : {CV_8UC3, CV_8UC1, CV_8UC4}) {
      expectSame(picture(rng, 640, 480, type, sparse), {96, 72});   // the map view
      expectSame(picture(rng, 640, 480, type, sparse), {320, 200}); // integral across, not down
      expectSame(picture(rng, 640, 480, type, sparse), {640, 479}); // one axis unchanged
      for (int trial = 0; trial < 12; ++trial) {
        const int w = rng.uniform(20, 700), h = rng.uniform(20, 500);
        expectSame(picture(rng, w, h, type, sparse), {rng.uniform(1, w + 1), rng.uniform(1, h + 1)});
      }
    }
  // An all-black image, and one lit pixel in a corner.
  cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  expectSame(black, {96, 72});
  black.at<cv::Vec3b>(479, 639) = {255, 1, 9};
  expectSame(black, {96, 72});
}

TEST(AreaResize, OtherCasesAreOpenCvs) {
  cv::RNG rng(3);
  expectSame(picture(rng, 640, 480, CV_8UC3, false), {320, 240});  // integral: OpenCV's box sums
  expectSame(picture(rng, 96, 72, CV_8UC3, false), {640, 480});    // enlarging
  expectSame(picture(rng, 96, 72, CV_8UC3, false), {96, 72});      // the same size
  cv::Mat f(48, 64, CV_32FC1);
  rng.fill(f, cv::RNG::UNIFORM, 0.0, 5.0);
  expectSame(f, {10, 7});  // floats
}

}  // namespace
}  // namespace navbench::feudalnav
