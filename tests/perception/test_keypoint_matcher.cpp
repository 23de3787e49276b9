// The keypoint matcher on synthetic images with a known answer: a texture
// warped by a known homography, an unrelated texture, a blank image; and the
// high-level manager's clusters on a sequence with known revisits.
#include "perception/DescriptorDistance.h"
#include "agents/feudalnav/KeypointClusters.h"
#include "perception/KeypointMatcher.h"

#include "core/Error.h"
#include "core/SeededRng.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace navbench::feudalnav {
namespace {
using namespace navbench::perception;

constexpr int kW = 320, kH = 240;

/// A seeded grey texture: smoothed noise under random ellipses, rectangles
/// and lines of random greys; every seed gives a different picture.
cv::Mat texture(uint64_t seed, int w = kW, int h = kH) {
  SeededRng rng(seed);
  cv::Mat img(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at<uchar>(y, x) = static_cast<uchar>(rng.range(60, 190));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 3.0);
  const int shapes = w * h / 400;
  for (int k = 0; k < shapes; ++k) {
    const cv::Point c(rng.range(0, w - 1), rng.range(0, h - 1));
    const cv::Scalar grey(rng.range(0, 255));
    switch (rng.range(0, 2)) {
      case 0:
        cv::ellipse(img, c, cv::Size(rng.range(2, 12), rng.range(2, 12)), rng.range(0, 179), 0, 360, grey, -1,
                    cv::LINE_AA);
        break;
      case 1:
        cv::rectangle(img, cv::Rect(c.x, c.y, rng.range(3, 14), rng.range(3, 14)), grey, -1);
        break;
      default:
        cv::line(img, c, c + cv::Point(rng.range(-15, 15), rng.range(-15, 15)), grey, rng.range(1, 3), cv::LINE_AA);
    }
  }
  return img;
}

/// A mild view change: rotation, scale, shift and a little perspective about
/// the image centre.
cv::Matx33d viewChange(double degrees, double scale, double dx, double dy, double tilt) {
  const double a = degrees * M_PI / 180.0, cx = kW / 2.0, cy = kH / 2.0;
  const cv::Matx33d to_centre(1, 0, -cx, 0, 1, -cy, 0, 0, 1), back(1, 0, cx + dx, 0, 1, cy + dy, 0, 0, 1);
  const cv::Matx33d rs(scale * std::cos(a), -scale * std::sin(a), 0, scale * std::sin(a), scale * std::cos(a), 0, tilt,
                       0.5 * tilt, 1);
  return back * rs * to_centre;
}

cv::Mat warp(const cv::Mat& img, const cv::Matx33d& h) {
  cv::Mat out;
  cv::warpPerspective(img, out, cv::Mat(h), img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

cv::Point2d apply(const cv::Matx33d& h, const cv::Point2f& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

struct MatcherKind {
  Detector detector;
  MatchFilter filter;
};
void PrintTo(const MatcherKind& k, std::ostream* os) { *os << detectorName(k.detector) << "/" << matchFilterName(k.filter); }

class KeypointMatcherTest : public ::testing::TestWithParam<MatcherKind> {
 protected:
  KeypointMatcher matcher() const {
    KeypointMatcherConfig c;
    c.detector = GetParam().detector;
    c.filter = GetParam().filter;
    return KeypointMatcher(c);
  }
};

TEST_P(KeypointMatcherTest, WarpedTextureMatchesWithInliersOnTheKnownHomography) {
  const KeypointMatcher m = matcher();
  const cv::Mat a = texture(1);
  const cv::Matx33d h = viewChange(12.0, 0.9, 15.0, -10.0, 2e-4);
  const MatchResult r = m.match(m.describe(a), m.describe(warp(a, h)));
  // AKAZE finds fewer keypoints on this small texture (77 matches, all inliers).
  const int want = GetParam().detector == Detector::Akaze ? 60 : 100;
  EXPECT_GE(r.tentative, want);
  EXPECT_GE(r.inliers, want * 4 / 5);
  EXPECT_GT(r.confidence, 0.7);
  EXPECT_LE(r.confidence, 1.0);
  EXPECT_NE(r.model, MatchModel::None);
  ASSERT_EQ(r.points_a.size(), static_cast<size_t>(r.inliers));
  ASSERT_EQ(r.points_b.size(), r.points_a.size());
  // The inlier pairs agree with the true warp, not just with the estimated
  // model: all of them when H won; when F won (it may: a 1 px point-to-line
  // test admits more), all but the odd mismatch lying along its epipolar line.
  // GMS passes matches without a ratio test, so more of them, and the
  // estimated H (3 px) admits the odd one just beyond 3 px of the true warp.
  int off = 0;
  for (size_t k = 0; k < r.points_a.size(); ++k) {
    const cv::Point2d p = apply(h, r.points_a[k]);
    off += std::hypot(p.x - r.points_b[k].x, p.y - r.points_b[k].y) >= 3.0;
  }
  const int slack = GetParam().filter == MatchFilter::Gms ? r.inliers / 100 : 0;
  EXPECT_LE(off, r.model == MatchModel::Homography ? slack : r.inliers / 50)
      << "of " << r.inliers << " inliers (" << r.tentative << " tentative), model " << static_cast<int>(r.model);
}

TEST_P(KeypointMatcherTest, MatchingIsDeterministicOnAnyThread) {
  const KeypointMatcher m = matcher();
  const cv::Mat a = texture(10);
  const Features fa = m.describe(a), fb = m.describe(warp(a, viewChange(-20.0, 1.1, 5.0, 5.0, -3e-4)));
  const MatchResult first = m.match(fa, fb);
  ASSERT_GT(first.inliers, 8);
  MatchResult other;
  std::thread([&] { other = m.match(fa, fb); }).join();
  for (const MatchResult& r : {m.match(fa, fb), other}) {
    EXPECT_EQ(r.tentative, first.tentative);
    EXPECT_EQ(r.inliers, first.inliers);
    EXPECT_EQ(r.confidence, first.confidence);
    EXPECT_EQ(r.points_b, first.points_b);
  }
}

TEST_P(KeypointMatcherTest, SameImageGivesFullConfidenceUnderHomography) {
  const KeypointMatcher m = matcher();
  const Features f = m.describe(texture(2));
  const MatchResult r = m.match(f, f);
  EXPECT_EQ(r.tentative, r.inliers);
  EXPECT_GE(r.inliers, 50);
  EXPECT_DOUBLE_EQ(r.confidence, 1.0);
  EXPECT_EQ(r.model, MatchModel::Homography);
  EXPECT_NEAR(r.geometry(0, 0) / r.geometry(2, 2), 1.0, 1e-3);
}

TEST_P(KeypointMatcherTest, UnrelatedTexturesGiveLowConfidence) {
  const KeypointMatcher m = matcher();
  const Features a = m.describe(texture(3));
  for (uint64_t seed : {4, 5, 6}) {
    const MatchResult r = m.match(a, m.describe(texture(seed)));
    EXPECT_LT(r.confidence, 0.15) << "seed " << seed << ": " << r.inliers << " of " << r.tentative;
    EXPECT_GE(r.confidence, 0.0);
  }
}

TEST_P(KeypointMatcherTest, BlankImageHasTooFewMatches) {
  const KeypointMatcher m = matcher();
  const Features blank = m.describe(cv::Mat(kH, kW, CV_8UC3, cv::Scalar(128, 128, 128)));
  EXPECT_LT(blank.size(), 8u);
  const MatchResult r = m.match(blank, m.describe(texture(7)));
  EXPECT_LT(r.tentative, 8);
  EXPECT_EQ(r.inliers, 0);
  EXPECT_EQ(r.confidence, 0.0);
  EXPECT_EQ(r.model, MatchModel::None);
  EXPECT_TRUE(r.points_a.empty());
}

TEST_P(KeypointMatcherTest, ColourAndGreyInputsGiveTheSameFeatures) {
  const KeypointMatcher m = matcher();
  const cv::Mat grey = texture(8);
  cv::Mat rgb;
  cv::cvtColor(grey, rgb, cv::COLOR_GRAY2RGB);
  EXPECT_EQ(m.describe(grey).size(), m.describe(rgb).size());
  EXPECT_GT(m.describe(grey).size(), 100u);
}


TEST(KeypointMatcher, SharedDescriptionsAreTheSameAndMadeOncePerSetting) {
  const cv::Mat img = texture(31);
  const KeypointMatcher orb, orb_few([] {
    KeypointMatcherConfig c;
    c.max_features = 200;
    return c;
  }());
  const Features plain = orb.describe(img);
  ASSERT_GT(plain.size(), 200u);
  EXPECT_EQ(describeShared(orb, img, nullptr).size(), plain.size());  // no memo: described
  FrameMemo memo;
  for (int call = 0; call < 2; ++call) {
    const Features f = describeShared(orb, img, &memo);
    EXPECT_EQ(memo.size(), 1u) << "call " << call;
    ASSERT_EQ(f.size(), plain.size());
    EXPECT_EQ(cv::norm(f.descriptors, plain.descriptors, cv::NORM_HAMMING), 0.0);
    EXPECT_EQ(f.keypoints.back().pt, plain.keypoints.back().pt);
  }
  // Another keypoint count, or another size, is another entry.
  EXPECT_LE(describeShared(orb_few, img, &memo).size(), 200u);
  cv::Mat half;
  cv::resize(img, half, cv::Size(img.cols / 2, img.rows / 2), 0, 0, cv::INTER_AREA);
  describeShared(orb, half, &memo);
  EXPECT_EQ(memo.size(), 3u);
}

bool sameMatch(const MatchResult& x, const MatchResult& y) {
  return x.tentative == y.tentative && x.inliers == y.inliers && x.confidence == y.confidence && x.model == y.model &&
         x.points_a == y.points_a && x.points_b == y.points_b;
}

TEST(KeypointMatcher, SharedMatchesAreWhatMatchGivesForEachMinConfidence) {
  KeypointMatcherConfig c;
  c.inlier_saturation = 1000;  // the tentative count caps the confidence well below 1
  const KeypointMatcher m(c);
  const cv::Mat a = texture(1);
  const Features frame = m.describe(a), near = m.describe(warp(a, viewChange(12.0, 0.9, 15.0, -10.0, 2e-4))),
                 far = m.describe(texture(2));
  const MatchResult full = m.match(frame, near);
  ASSERT_GT(full.inliers, 20);
  const double cap = full.tentative / 1000.0;  // min_confidence above this skips the geometry
  ASSERT_LT(cap, 0.6);
  const double below = cap / 2.0, above = cap * 1.5;
  ASSERT_EQ(m.match(frame, near, above).inliers, 0);
  FrameMemo memo;
  // Skipped first, then asked with the geometry (run now), then both again
  // (from the memo); another image is its own entry.
  for (const double bound : {above, below, above, below, 0.0}) {
    EXPECT_TRUE(sameMatch(matchShared(m, frame, near, bound, &memo), m.match(frame, near, bound))) << bound;
    EXPECT_TRUE(sameMatch(matchShared(m, frame, far, bound, &memo), m.match(frame, far, bound))) << bound;
  }
  EXPECT_EQ(memo.size(), 1u);
  EXPECT_TRUE(sameMatch(matchShared(m, frame, near, 0.0, nullptr), full));  // no memo: matched
  // The memo belongs to one frame: what it holds is the answer (a frame with
  // no keypoints, asked through it, gets the kept match).
  Features empty;
  empty.image_size = frame.image_size;
  EXPECT_TRUE(sameMatch(matchShared(m, empty, near, 0.0, &memo), full));
  // Other settings are another entry.
  KeypointMatcherConfig c2 = c;
  c2.ratio = 0.8;
  EXPECT_EQ(matchShared(KeypointMatcher(c2), empty, near, 0.0, &memo).tentative, 0);
  EXPECT_EQ(memo.size(), 2u);
}

TEST(KeypointMatcher, ConfidenceFormula) {
  const KeypointMatcherConfig c;  // saturation 50, at least 8 tentative
  EXPECT_DOUBLE_EQ(matchConfidence(100, 25, c), 0.25 * 0.5);
  EXPECT_DOUBLE_EQ(matchConfidence(100, 80, c), 0.8);
  EXPECT_DOUBLE_EQ(matchConfidence(8, 8, c), 8.0 / 50.0);
  EXPECT_EQ(matchConfidence(7, 7, c), 0.0);
  EXPECT_EQ(matchConfidence(100, 0, c), 0.0);
  for (int t = 8; t <= 200; t += 7)
    for (int i = 0; i <= t; i += 3) {
      const double v = matchConfidence(t, i, c);
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
}

TEST(KeypointMatcher, BadConfigAndInputsAreNamed) {
  KeypointMatcherConfig c;
  c.min_tentative = 5;
  EXPECT_THROW({ KeypointMatcher m(c); }, Error);
  c = {};
  c.ratio = 1.5;
  EXPECT_THROW({ KeypointMatcher m(c); }, Error);
  try {
    detectorFromName("surf", "--detector");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--detector"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("surf"), std::string::npos);
  }
  KeypointMatcherConfig sift;
  sift.detector = Detector::Sift;
  const KeypointMatcher m(sift);
  EXPECT_THROW(m.describe(cv::Mat()), Error);
  EXPECT_THROW(m.describe(cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.5))), Error);
  KeypointMatcherConfig orb;
  orb.detector = Detector::Orb;
  const KeypointMatcher mo(orb);
  EXPECT_THROW(m.match(m.describe(texture(9)), mo.describe(texture(9))), Error);
}

/// Random 8-bit descriptors, rows x cols.
cv::Mat randomDescriptors(uint64_t seed, int rows, int cols) {
  SeededRng rng(seed);
  cv::Mat m(rows, cols, CV_8U);
  for (int i = 0; i < rows; ++i)
    for (int k = 0; k < cols; ++k) m.at<uint8_t>(i, k) = static_cast<uint8_t>(rng.range(0, 255));
  return m;
}

// Sizes off the kernels' blocks (4 rows, 16 columns), and SIFT's and ORB's lengths.
TEST(KeypointDistance, SquaredL2KernelsEqualTheIntegerReference) {
  for (const auto& [na, nb] : {std::pair{1, 1}, {5, 17}, {37, 53}, {64, 48}}) {
    const cv::Mat a = randomDescriptors(30, na, 128), b = randomDescriptors(31, nb, 128);
    std::vector<float> best, portable;
    squaredL2Matrix(a, b, best, DistanceKernel::Best);
    squaredL2Matrix(a, b, portable, DistanceKernel::Portable);
    ASSERT_EQ(best.size(), static_cast<size_t>(na * nb));
    ASSERT_EQ(portable.size(), best.size());
    for (int i = 0; i < na; ++i)
      for (int j = 0; j < nb; ++j) {
        int64_t ref = 0;
        for (int k = 0; k < 128; ++k) {
          const int d = static_cast<int>(a.at<uint8_t>(i, k)) - b.at<uint8_t>(j, k);
          ref += d * d;
        }
        const size_t at = static_cast<size_t>(i * nb + j);
        ASSERT_EQ(best[at], static_cast<float>(ref)) << i << "," << j;
        ASSERT_EQ(portable[at], static_cast<float>(ref)) << i << "," << j;
      }
  }
}

TEST(KeypointDistance, HammingKernelsEqualTheBitCount) {
  for (const int cols : {32, 24, 13}) {
    const cv::Mat a = randomDescriptors(32, 19, cols), b = randomDescriptors(33, 23, cols);
    std::vector<int32_t> best, portable;
    hammingMatrix(a, b, best, DistanceKernel::Best);
    hammingMatrix(a, b, portable, DistanceKernel::Portable);
    for (int i = 0; i < a.rows; ++i)
      for (int j = 0; j < b.rows; ++j) {
        int ref = 0;
        for (int k = 0; k < cols; ++k)
          for (int bit = 0; bit < 8; ++bit) ref += ((a.at<uint8_t>(i, k) ^ b.at<uint8_t>(j, k)) >> bit) & 1;
        const size_t at = static_cast<size_t>(i * b.rows + j);
        ASSERT_EQ(best[at], ref) << cols << " bytes, " << i << "," << j;
        ASSERT_EQ(portable[at], ref) << cols << " bytes, " << i << "," << j;
      }
  }
  std::vector<int32_t> out;
  EXPECT_THROW(hammingMatrix(randomDescriptors(1, 2, 32), randomDescriptors(2, 2, 16), out), Error);
}

// Against a sort of each row and column: the least, the second least (ties
// count twice) and the first index of the least. Small values give many
// ties; widths off the 8-lane blocks exercise the tails.
TEST(KeypointDistance, NearestTwoKernelsEqualASortedReference) {
  for (const auto& [na, nb] : {std::pair{1, 1}, {3, 7}, {17, 9}, {40, 64}, {33, 101}}) {
    for (const int spread : {3, 1000}) {
      SeededRng rng(static_cast<uint64_t>(na * 1000 + nb + spread));
      std::vector<int32_t> dist(static_cast<size_t>(na * nb));
      for (auto& v : dist) v = static_cast<int32_t>(rng.range(0, spread));
      auto two = [](std::vector<int32_t> v, int& arg, const std::vector<int32_t>& order) {
        arg = static_cast<int>(std::min_element(order.begin(), order.end()) - order.begin());
        std::sort(v.begin(), v.end());
        return std::pair{v[0], v.size() > 1 ? v[1] : std::numeric_limits<int32_t>::max()};
      };
      for (const DistanceKernel kernel : {DistanceKernel::Best, DistanceKernel::Portable}) {
        NearestTwo<int32_t> n;
        nearestTwo(dist.data(), static_cast<size_t>(na), static_cast<size_t>(nb), n, kernel);
        for (int i = 0; i < na; ++i) {
          const std::vector<int32_t> row(dist.begin() + i * nb, dist.begin() + (i + 1) * nb);
          int arg = -1;
          const auto [best, second] = two(row, arg, row);
          ASSERT_EQ(n.row_best[static_cast<size_t>(i)], best) << na << "x" << nb << " row " << i;
          ASSERT_EQ(n.row_second[static_cast<size_t>(i)], second) << na << "x" << nb << " row " << i;
          ASSERT_EQ(n.row_arg[static_cast<size_t>(i)], arg) << na << "x" << nb << " row " << i;
        }
        for (int j = 0; j < nb; ++j) {
          std::vector<int32_t> col;
          for (int i = 0; i < na; ++i) col.push_back(dist[static_cast<size_t>(i * nb + j)]);
          int arg = -1;
          const auto [best, second] = two(col, arg, col);
          ASSERT_EQ(n.col_best[static_cast<size_t>(j)], best) << na << "x" << nb << " column " << j;
          ASSERT_EQ(n.col_second[static_cast<size_t>(j)], second) << na << "x" << nb << " column " << j;
          ASSERT_EQ(n.col_arg[static_cast<size_t>(j)], arg) << na << "x" << nb << " column " << j;
        }
      }
    }
  }
}

/// Views of two places: crops of two big textures, seen again after small
/// view changes.
struct Revisits {
  std::vector<cv::Mat> views;
  std::vector<int> place;
};

Revisits revisits() {
  const cv::Mat p0 = texture(20, 480, 360), p1 = texture(21, 480, 360);
  auto view = [](const cv::Mat& big, int x, int y, const cv::Matx33d& h) {
    return warp(big(cv::Rect(x, y, kW, kH)).clone(), h);
  };
  const cv::Matx33d id = cv::Matx33d::eye();
  Revisits r;
  r.views = {view(p0, 60, 50, id),                                    // A
             view(p0, 80, 60, viewChange(5.0, 1.0, 0.0, 0.0, 0.0)),   // A'
             view(p1, 40, 40, id),                                    // B
             view(p1, 60, 70, viewChange(-8.0, 0.95, 0.0, 0.0, 1e-4)),// B'
             view(p0, 40, 40, viewChange(-6.0, 1.05, 0.0, 0.0, 0.0)), // A''
             view(p1, 30, 60, viewChange(4.0, 1.0, 0.0, 0.0, 0.0))};  // B''
  r.place = {0, 0, 1, 1, 0, 1};
  return r;
}

TEST_P(KeypointMatcherTest, RevisitsJoinTheirPlacesCentre) {
  const KeypointMatcher m = matcher();
  const Revisits rv = revisits();
  std::vector<Features> seq;
  for (const cv::Mat& v : rv.views) seq.push_back(m.describe(v));
  const KeypointClusters c = clusterSequence(seq, m, 0.5);
  EXPECT_EQ(c.clusterOf(), (std::vector<int>{0, 0, 1, 1, 0, 1}));
  EXPECT_EQ(c.centres(), (std::vector<size_t>{0, 2}));
  EXPECT_EQ(c.frames(), (std::vector<size_t>{0, 1, 2, 3, 4, 5}));
}

TEST_P(KeypointMatcherTest, SharedCentresCarryOverToTheNextTrajectory) {
  const KeypointMatcher m = matcher();
  const Revisits rv = revisits();
  std::vector<Features> seq;
  for (const cv::Mat& v : rv.views) seq.push_back(m.describe(v));
  seq.push_back(m.describe(texture(22)));  // a third place
  const ClusterConfidence conf = [&](size_t f, size_t c) { return m.match(seq[f], seq[c]).confidence; };
  KeypointClusters first(0.5);
  for (size_t i : {0, 2}) first.add(i, conf);  // A, B
  // The second trajectory starts from those centres: its first frame, B',
  // is no new centre.
  KeypointClusters second(0.5, first.centres());
  for (size_t i : {3, 6, 4}) second.add(i, conf);  // B', C, A''
  EXPECT_EQ(second.clusterOf(), (std::vector<int>{1, 2, 0}));
  EXPECT_EQ(second.centres(), (std::vector<size_t>{0, 2, 6}));
  // Unshared, its first frame is a centre.
  KeypointClusters alone(0.5);
  EXPECT_EQ(alone.add(3, conf), 0);
  EXPECT_EQ(alone.add(4, conf), 1);
}

INSTANTIATE_TEST_SUITE_P(Detectors, KeypointMatcherTest,
                         ::testing::Values(MatcherKind{Detector::Sift, MatchFilter::Ratio},
                                           MatcherKind{Detector::Orb, MatchFilter::Ratio},
                                           MatcherKind{Detector::Akaze, MatchFilter::Ratio},
                                           MatcherKind{Detector::Orb, MatchFilter::Gms}),
                         [](const auto& info) {
                           return std::string(detectorName(info.param.detector)) + "_" + matchFilterName(info.param.filter);
                         });

TEST(KeypointClusters, TiesGoToTheOlderCentreAndAlphaIsInclusive) {
  KeypointClusters c(0.5);
  const ClusterConfidence half = [](size_t, size_t) { return 0.5; };
  EXPECT_EQ(c.add(0, half), 0);
  EXPECT_EQ(c.add(1, [](size_t, size_t) { return 0.49; }), 1);
  EXPECT_EQ(c.add(2, half), 0);
  EXPECT_EQ(c.centres(), (std::vector<size_t>{0, 1}));
  EXPECT_THROW(KeypointClusters(1.5), Error);
  EXPECT_THROW(KeypointClusters(std::nan("")), Error);
}

TEST(KeypointClusters, PurityCountsSameClusterPairsWithinDistanceAndTurn) {
  auto pose = [](float x, float z, float yaw_deg) {
    sim::Pose p;
    p.position = {x, 0.0f, z};
    p.yaw = static_cast<float>(yaw_deg * M_PI / 180.0);
    return p;
  };
  // Cluster 0: three frames; (0,1) close, (0,2) too far, (1,2) too far.
  // Cluster 1: (3,4) close across the +-180 degree wrap; (3,5), (4,5) turned 60+.
  const std::vector<sim::Pose> poses = {pose(0, 0, 0),    pose(1.4f, 0, 40),  pose(3, 0, 0),
                                        pose(5, 5, 170),  pose(5, 5, -170),   pose(5, 5, 110)};
  const ClusterPurity p = clusterPurity({0, 0, 0, 1, 1, 1}, poses);
  EXPECT_EQ(p.pairs, 6);
  EXPECT_EQ(p.close, 2);
  EXPECT_EQ(p.too_far, 2);
  EXPECT_EQ(p.turned, 2);
  EXPECT_DOUBLE_EQ(p.purity(), 2.0 / 6.0);
  EXPECT_EQ(clusterPurity({0, 1, 2, 3, 4, 5}, poses).pairs, 0);
  EXPECT_DOUBLE_EQ(clusterPurity({0, 1, 2, 3, 4, 5}, poses).purity(), 1.0);
  EXPECT_THROW(clusterPurity({0, 1}, poses), Error);
}

}  // namespace
}  // namespace navbench::feudalnav
