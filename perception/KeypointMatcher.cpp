#include "perception/KeypointMatcher.h"

#include "perception/DescriptorDistance.h"
#include "perception/GmsFilter.h"
#include "core/Error.h"

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace navbench::perception {

namespace {

cv::Mat toGrey(const cv::Mat& image) {
  if (image.empty()) fail("KeypointMatcher::describe: empty image");
  if (image.depth() != CV_8U) fail("KeypointMatcher::describe: image depth {} is not 8-bit", image.depth());
  cv::Mat grey;
  switch (image.channels()) {
    case 1: return image;
    case 3: cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY); return grey;
    case 4: cv::cvtColor(image, grey, cv::COLOR_RGBA2GRAY); return grey;
    default: fail("KeypointMatcher::describe: {} channels (want 1, 3 or 4)", image.channels());
  }
}

cv::Ptr<cv::Feature2D> makeDetector(const KeypointMatcherConfig& c) {
  // Made per call: OpenCV does not promise that one detector may run on
  // several threads, and making one costs microseconds.
  if (c.detector == Detector::Sift)
    return cv::SIFT::create(c.max_features, 3, 0.04, 10, 1.6, CV_8U);  // 8-bit: 4x less to store and to compare
  if (c.detector == Detector::Akaze) return cv::AKAZE::create();   // the strongest max_features are kept in describe()
  return cv::ORB::create(c.max_features);
}

/// Mutual nearest neighbours that pass the ratio test in both directions
/// (every mutual pair with `ratio` 0: no test), read off the two nearest of
/// every row and column of the na x nb distance matrix (smaller is nearer).
/// `ratio` applies to the matrix's values (squared for squared distances).
template <typename T>
void mutualRatioMatches(const Features& a, const Features& b, const NearestTwo<T>& n, double ratio,
                        std::vector<cv::Point2f>& pa, std::vector<cv::Point2f>& pb) {
  const T kNone = std::numeric_limits<T>::max();
  // A lone candidate (second == kNone) passes: there is nothing to confuse it with.
  auto passes = [&](T best, T second) {
    return ratio == 0.0 || second == kNone || static_cast<double>(best) < ratio * static_cast<double>(second);
  };
  for (size_t i = 0; i < a.size(); ++i) {
    const int j = n.row_arg[i];
    if (j < 0 || n.col_arg[static_cast<size_t>(j)] != static_cast<int>(i)) continue;
    if (!passes(n.row_best[i], n.row_second[i])) continue;
    if (!passes(n.col_best[static_cast<size_t>(j)], n.col_second[static_cast<size_t>(j)])) continue;
    pa.push_back(a.keypoints[i].pt);
    pb.push_back(b.keypoints[static_cast<size_t>(j)].pt);
  }
}

/// Per-thread distance matrices, reused: a match neither allocates nor
/// faults pages in (~1.4 MB a matrix at 600 keypoints).
struct Scratch {
  std::vector<float> l2;
  std::vector<int32_t> hamming;
  NearestTwo<float> l2_nearest;
  NearestTwo<int32_t> hamming_nearest;
};
thread_local Scratch scratch;

/// Tentative matches of a and b (same detector, both non-empty).
void tentativeMatches(const Features& a, const Features& b, const KeypointMatcherConfig& c,
                      std::vector<cv::Point2f>& pa, std::vector<cv::Point2f>& pb) {
  const bool gms = c.filter == MatchFilter::Gms;
  const double ratio = gms ? 0.0 : c.ratio;
  if (c.detector != Detector::Sift) {  // binary descriptors
    hammingMatrix(a.descriptors, b.descriptors, scratch.hamming);
    nearestTwo(scratch.hamming.data(), a.size(), b.size(), scratch.hamming_nearest);
    mutualRatioMatches(a, b, scratch.hamming_nearest, ratio, pa, pb);
  } else {
    squaredL2Matrix(a.descriptors, b.descriptors, scratch.l2);
    nearestTwo(scratch.l2.data(), a.size(), b.size(), scratch.l2_nearest);
    mutualRatioMatches(a, b, scratch.l2_nearest, ratio * ratio, pa, pb);  // squared distances, squared ratio
  }
  if (!gms || pa.empty()) return;
  // The paper's 20 x 20 grid is made for ~10,000 keypoints; with a
  // thousand a cell would hold one match or none and the statistics would
  // say nothing. The grid keeps about 8 matches a cell instead.
  GmsConfig gc;
  gc.grid = std::clamp(static_cast<int>(std::lround(std::sqrt(static_cast<double>(pa.size()) / 8.0))), 4, 20);
  const std::vector<uint8_t> keep = gmsInliers(pa, a.image_size, pb, b.image_size, gc);
  size_t n = 0;
  for (size_t k = 0; k < pa.size(); ++k)
    if (keep[k]) {
      pa[n] = pa[k];
      pb[n] = pb[k];
      ++n;
    }
  pa.resize(n);
  pb.resize(n);
}

int countMask(const cv::Mat& mask) { return mask.empty() ? 0 : cv::countNonZero(mask); }

}  // namespace

Detector detectorFromName(const std::string& name, const std::string& field) {
  if (name == "sift") return Detector::Sift;
  if (name == "orb") return Detector::Orb;
  if (name == "akaze") return Detector::Akaze;
  fail("{}: unknown detector '{}' (want sift, orb or akaze)", field, name);
}

const char* detectorName(Detector d) { return d == Detector::Sift ? "sift" : d == Detector::Akaze ? "akaze" : "orb"; }

MatchFilter matchFilterFromName(const std::string& name, const std::string& field) {
  if (name == "ratio") return MatchFilter::Ratio;
  if (name == "gms") return MatchFilter::Gms;
  fail("{}: unknown match filter '{}' (want ratio or gms)", field, name);
}

const char* matchFilterName(MatchFilter f) { return f == MatchFilter::Gms ? "gms" : "ratio"; }

double matchConfidence(int tentative, int inliers, const KeypointMatcherConfig& config) {
  if (tentative < config.min_tentative || tentative <= 0 || inliers <= 0) return 0.0;
  const double n_in = std::min(inliers, tentative);
  return n_in / tentative * std::min(1.0, n_in / config.inlier_saturation);
}

KeypointMatcher::KeypointMatcher(KeypointMatcherConfig config) : config_(config) {
  const KeypointMatcherConfig& c = config_;
  if (c.max_features < 8) fail("KeypointMatcherConfig.max_features: {} (want >= 8)", c.max_features);
  if (!(c.ratio > 0.0 && c.ratio <= 1.0)) fail("KeypointMatcherConfig.ratio: {} (want in (0, 1])", c.ratio);
  // The fundamental matrix needs 8 correspondences (7 give up to three).
  if (c.min_tentative < 8) fail("KeypointMatcherConfig.min_tentative: {} (want >= 8)", c.min_tentative);
  if (!(c.f_threshold_px > 0.0)) fail("KeypointMatcherConfig.f_threshold_px: {} (want > 0)", c.f_threshold_px);
  if (!(c.h_threshold_px > 0.0)) fail("KeypointMatcherConfig.h_threshold_px: {} (want > 0)", c.h_threshold_px);
  if (c.inlier_saturation < 1) fail("KeypointMatcherConfig.inlier_saturation: {} (want >= 1)", c.inlier_saturation);
  if (c.ransac_iterations < 1) fail("KeypointMatcherConfig.ransac_iterations: {} (want >= 1)", c.ransac_iterations);
  if (!(c.ransac_confidence > 0.0 && c.ransac_confidence < 1.0))
    fail("KeypointMatcherConfig.ransac_confidence: {} (want in (0, 1))", c.ransac_confidence);
}

Features KeypointMatcher::describe(const cv::Mat& image) const {
  const cv::Mat grey = toGrey(image);
  Features f;
  f.image_size = grey.size();
  const cv::Ptr<cv::Feature2D> detector = makeDetector(config_);
  if (config_.detector == Detector::Akaze) {
    detector->detect(grey, f.keypoints);
    cv::KeyPointsFilter::retainBest(f.keypoints, config_.max_features);
    detector->compute(grey, f.keypoints, f.descriptors);
  } else {
    detector->detectAndCompute(grey, cv::noArray(), f.keypoints, f.descriptors);
  }
  if (f.descriptors.empty()) f.keypoints.clear();
  NAVBENCH_ASSERT(f.descriptors.rows == static_cast<int>(f.keypoints.size()));
  NAVBENCH_ASSERT(f.descriptors.empty() || f.descriptors.type() == CV_8U);
  return f;
}

MatchResult KeypointMatcher::match(const Features& a, const Features& b, double min_confidence) const {
  MatchResult r;
  if (!a.descriptors.empty() && !b.descriptors.empty() && a.descriptors.cols != b.descriptors.cols)
    fail("KeypointMatcher::match: descriptors of {} and {} bytes (features from different detectors?)",
         a.descriptors.cols, b.descriptors.cols);
  std::vector<cv::Point2f> pa, pb;
  if (a.size() > 0 && b.size() > 0) tentativeMatches(a, b, config_, pa, pb);
  r.tentative = static_cast<int>(pa.size());
  if (r.tentative < config_.min_tentative) return r;
  // inliers <= tentative bounds the confidence by min(1, tentative / saturation).
  if (std::min(1.0, static_cast<double>(r.tentative) / config_.inlier_saturation) < min_confidence) return r;

  // OpenCV's USAC (RANSAC with local optimisation, and F's planar
  // degeneracy check; seeded, so deterministic): on the quick set's
  // neighbouring frames confidence 0.71 against plain RANSAC's 0.66, in
  // three quarters of the time.
  cv::Mat f_mask, h_mask;
  const cv::Mat F = cv::findFundamentalMat(pa, pb, cv::USAC_DEFAULT, config_.f_threshold_px, config_.ransac_confidence,
                                           config_.ransac_iterations, f_mask);
  const cv::Mat H = cv::findHomography(pa, pb, cv::USAC_DEFAULT, config_.h_threshold_px, h_mask, config_.ransac_iterations,
                                       config_.ransac_confidence);
  // A failed estimate returns an empty (or, for F from 7 points, stacked) matrix: no inliers.
  const int f_in = F.rows == 3 && F.cols == 3 ? countMask(f_mask) : 0;
  const int h_in = H.rows == 3 && H.cols == 3 ? countMask(h_mask) : 0;
  if (f_in == 0 && h_in == 0) return r;
  // Ties go to H: it is the tighter model (a point-to-point error, not point-to-line).
  const bool use_h = h_in >= f_in;
  const cv::Mat& mask = use_h ? h_mask : f_mask;
  r.model = use_h ? MatchModel::Homography : MatchModel::Fundamental;
  cv::Mat g;
  (use_h ? H : F).convertTo(g, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.geometry(i, j) = g.at<double>(i, j);
  r.inliers = use_h ? h_in : f_in;
  r.points_a.reserve(static_cast<size_t>(r.inliers));
  r.points_b.reserve(static_cast<size_t>(r.inliers));
  for (int k = 0; k < r.tentative; ++k) {
    if (!mask.at<uchar>(k)) continue;
    r.points_a.push_back(pa[static_cast<size_t>(k)]);
    r.points_b.push_back(pb[static_cast<size_t>(k)]);
  }
  r.confidence = matchConfidence(r.tentative, r.inliers, config_);
  return r;
}

namespace {

/// Only what describe() reads: the detector, the keypoint count, the size.
std::string keypointsKey(const KeypointMatcher& matcher, const cv::Mat& image) {
  const KeypointMatcherConfig& c = matcher.config();
  return fmt::format("keypoints {} {} {}x{}", detectorName(c.detector), c.max_features, image.cols, image.rows);
}

}  // namespace

Features describeShared(const KeypointMatcher& matcher, const cv::Mat& image, FrameMemo* memo) {
  if (!memo) return matcher.describe(image);
  const std::string key = keypointsKey(matcher, image);
  if (const Features* f = memo->find<Features>(key)) return *f;
  return memo->put(key, matcher.describe(image));
}

bool describedShared(const KeypointMatcher& matcher, const cv::Mat& image, const FrameMemo* memo) {
  return memo && memo->find<Features>(keypointsKey(matcher, image));
}

/// One match kept in a frame's memo: the other image's features (to know it
/// again), the min_confidence it was asked with, and the answer. Not in an
/// anonymous namespace: the memo's std::any compares types by name, and the
/// torch agents' module holds its own copy of this code.
struct SharedMatch {
  Features other;
  double min_confidence = 0.0;
  MatchResult result;
};

namespace {

bool sameFeatures(const Features& a, const Features& b) {
  if (a.image_size != b.image_size || a.size() != b.size() || a.descriptors.size() != b.descriptors.size() ||
      a.descriptors.type() != b.descriptors.type())
    return false;
  for (size_t k = 0; k < a.size(); ++k)
    if (a.keypoints[k].pt != b.keypoints[k].pt) return false;
  for (int r = 0; r < a.descriptors.rows; ++r)
    if (std::memcmp(a.descriptors.ptr(r), b.descriptors.ptr(r), a.descriptors.cols * a.descriptors.elemSize()) != 0)
      return false;
  return true;
}

}  // namespace

MatchResult matchShared(const KeypointMatcher& matcher, const Features& frame, const Features& other,
                        double min_confidence, FrameMemo* memo) {
  if (!memo) return matcher.match(frame, other, min_confidence);
  // Everything match() reads besides the two feature sets.
  const KeypointMatcherConfig& c = matcher.config();
  const std::string key = fmt::format("match {} {} {}x{} {} {} {} {} {} {} {} {}", detectorName(c.detector), c.max_features,
                                      frame.image_size.width, frame.image_size.height, c.ratio, matchFilterName(c.filter),
                                      c.min_tentative,
                                      c.f_threshold_px, c.h_threshold_px, c.inlier_saturation, c.ransac_iterations,
                                      c.ransac_confidence);
  auto* kept = memo->find<std::vector<SharedMatch>>(key);
  if (!kept) kept = &memo->put(key, std::vector<SharedMatch>{});
  for (auto it = kept->begin(); it != kept->end(); ++it) {
    if (!sameFeatures(it->other, other)) continue;
    // match() skips the geometry exactly when the tentative count caps the
    // confidence below what it is asked for; a kept answer serves any
    // request unless it was skipped where this one would not be.
    const MatchResult& r = it->result;
    const double cap = std::min(1.0, static_cast<double>(r.tentative) / c.inlier_saturation);
    if (r.tentative < c.min_tentative) return r;
    if (cap < min_confidence) {
      MatchResult skipped;
      skipped.tentative = r.tentative;
      return skipped;
    }
    if (cap >= it->min_confidence) return r;  // the geometry was run
    kept->erase(it);
    break;
  }
  kept->push_back({other, min_confidence, matcher.match(frame, other, min_confidence)});
  return kept->back().result;
}

}  // namespace navbench::perception
