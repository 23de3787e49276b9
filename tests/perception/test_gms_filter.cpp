// Grid-based motion statistics on hand-built correspondences whose answer
// is worked out by hand: a coherent cluster is kept and a lone match is not
// (the paper's threshold, alpha * sqrt(mean matches per cell of the block)),
// a whole image moving together is kept while scattered outliers are
// dropped, and bad input is a named error.
#include "perception/GmsFilter.h"

#include "core/Error.h"
#include "core/SeededRng.h"

#include <gtest/gtest.h>

#include <numeric>

namespace navbench::perception {
namespace {

const cv::Size kSize(200, 200);  // grid 20: cells of 10 x 10 px

TEST(GmsFilter, KeepsACoherentCellAndDropsALoneMatch) {
  std::vector<cv::Point2f> a, b;
  // Ten matches from cell (3, 3) to cell (12, 7): block score 10 against
  // 6 * sqrt(10 / 9) = 6.3 (the block holds those ten matches alone): kept.
  for (int k = 0; k < 10; ++k) {
    a.emplace_back(32.0f + static_cast<float>(k % 5), 33.0f + static_cast<float>(k / 5));
    b.emplace_back(122.0f + static_cast<float>(k % 5), 73.0f + static_cast<float>(k / 5));
  }
  // One match from cell (15, 15) to (2, 18): score 1 against 6 * sqrt(1 / 9) = 2: dropped.
  a.emplace_back(155.0f, 155.0f);
  b.emplace_back(25.0f, 185.0f);
  const std::vector<uint8_t> keep = gmsInliers(a, kSize, b, kSize);
  ASSERT_EQ(keep.size(), 11u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(keep[static_cast<size_t>(k)], 1) << k;
  EXPECT_EQ(keep[10], 0);
}

TEST(GmsFilter, ThresholdIsTheBlocksMeanCountNotTheCellsAlone) {
  // Four matches from cell (5, 5) to (9, 9) with 32 unrelated matches
  // leaving the neighbouring cell (6, 5) for scattered places: the block
  // holds 36 matches, so the bar is 6 * sqrt(36 / 9) = 12 > 4 and the four
  // are dropped; alone (bar 6 * sqrt(4 / 9) = 4, not exceeded) they are
  // dropped too, and six alone (bar 4.9) are kept.
  const auto cluster = [](int n, std::vector<cv::Point2f>& a, std::vector<cv::Point2f>& b) {
    for (int k = 0; k < n; ++k) {
      a.emplace_back(51.0f + static_cast<float>(k), 55.0f);
      b.emplace_back(91.0f + static_cast<float>(k), 95.0f);
    }
  };
  std::vector<cv::Point2f> a, b;
  cluster(4, a, b);
  SeededRng rng(3);
  for (int k = 0; k < 32; ++k) {
    a.emplace_back(61.0f + static_cast<float>(k % 8), 51.0f + static_cast<float>(k / 8));
    b.emplace_back(static_cast<float>(rng.range(0, 199)), static_cast<float>(rng.range(150, 199)));
  }
  std::vector<uint8_t> keep = gmsInliers(a, kSize, b, kSize);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(keep[static_cast<size_t>(k)], 0) << k;

  std::vector<cv::Point2f> a4, b4, a6, b6;
  cluster(4, a4, b4);
  cluster(6, a6, b6);
  keep = gmsInliers(a4, kSize, b4, kSize);
  EXPECT_EQ(std::accumulate(keep.begin(), keep.end(), 0), 0);
  keep = gmsInliers(a6, kSize, b6, kSize);
  EXPECT_EQ(std::accumulate(keep.begin(), keep.end(), 0), 6);
}

TEST(GmsFilter, KeepsATranslatedImageAndDropsScatteredOutliers) {
  // 3,000 matches on a 640 x 480 image shifted by (23, -11) px (7.5 a cell,
  // the dense regime GMS is made for), and 750 matches to random places. A
  // cell keeps only the matches into its best cell of b, so true matches
  // split by b's cell borders are lost: about half are kept.
  const cv::Size size(640, 480);
  SeededRng rng(11);
  std::vector<cv::Point2f> a, b;
  for (int k = 0; k < 3000; ++k) {
    const cv::Point2f p(static_cast<float>(rng.range(40, 599)), static_cast<float>(rng.range(20, 459)));
    a.push_back(p);
    b.push_back(p + cv::Point2f(23.0f, -11.0f));
  }
  for (int k = 0; k < 750; ++k) {
    a.emplace_back(static_cast<float>(rng.range(0, 639)), static_cast<float>(rng.range(0, 479)));
    b.emplace_back(static_cast<float>(rng.range(0, 639)), static_cast<float>(rng.range(0, 479)));
  }
  const std::vector<uint8_t> keep = gmsInliers(a, size, b, size);
  const int kept_true = std::accumulate(keep.begin(), keep.begin() + 3000, 0);
  const int kept_false = std::accumulate(keep.begin() + 3000, keep.end(), 0);
  EXPECT_GE(kept_true, 1500);  // half
  EXPECT_LE(kept_false, 15);   // 2%
}

TEST(GmsFilter, BadInputIsANamedError) {
  const std::vector<cv::Point2f> one{{1.0f, 1.0f}}, none;
  EXPECT_THROW(gmsInliers(one, kSize, none, kSize), Error);
  EXPECT_THROW(gmsInliers(one, cv::Size(0, 10), one, kSize), Error);
  GmsConfig c;
  c.grid = 1;
  EXPECT_THROW(gmsInliers(one, kSize, one, kSize, c), Error);
  EXPECT_TRUE(gmsInliers(none, kSize, none, kSize).empty());
}

}  // namespace
}  // namespace navbench::perception
