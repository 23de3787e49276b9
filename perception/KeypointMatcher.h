#pragma once
// FeudalNav's keypoint matcher, OpenCV's stand-in for SuperGlue (whose
// weights are not available offline). One matcher serves the high-level
// manager's clustering and, later, goal matching and stopping:
//  - describe(): keypoints and descriptors of one image (ORB, SIFT or AKAZE
//    on greyscale), computed once per frame;
//  - match(): mutual nearest neighbours that pass Lowe's ratio test both
//    ways (or, with the GMS filter, mutual nearest neighbours kept by grid
//    motion statistics, GmsFilter.h), then a fundamental matrix (1 px) and a homography (3 px) by
//    RANSAC (OpenCV's USAC); the larger inlier set wins (a turn in place is
//    a pure rotation, which H models exactly and F only degenerately; a
//    step forward needs F);
//  - confidence c = (inliers / tentative) * min(1, inliers / saturation),
//    0 below min_tentative tentative matches.
// Unlike SuperGlue's learned per-match score, c is geometry-verified and
// per image pair; textureless views give few matches and c = 0.
#include "core/FrameMemo.h"

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <string>
#include <vector>

namespace navbench::perception {

enum class Detector { Sift, Orb, Akaze };

/// How tentative matches are chosen from mutual nearest neighbours.
enum class MatchFilter {
  Ratio,  ///< Lowe's ratio test, both ways
  Gms,    ///< grid-based motion statistics (GmsFilter.h), no ratio test
};

/// "sift", "orb" or "akaze"; throws navbench::Error naming `field` and the value otherwise.
Detector detectorFromName(const std::string& name, const std::string& field = "detector");
const char* detectorName(Detector d);
/// "ratio" or "gms"; throws navbench::Error naming `field` and the value otherwise.
MatchFilter matchFilterFromName(const std::string& name, const std::string& field = "filter");
const char* matchFilterName(MatchFilter f);

struct KeypointMatcherConfig {
  /// ORB: on navbench's frames it gives purer clusters for the count than
  /// SIFT, describes 10x faster and matches as fast (README, "clusters").
  Detector detector = Detector::Orb;
  int max_features = 1024;        ///< strongest keypoints kept per image
  double ratio = 0.75;            ///< Lowe's ratio: best distance < ratio * second best, both ways
  MatchFilter filter = MatchFilter::Ratio;
  int min_tentative = 8;          ///< fewer mutual matches: confidence 0, no geometry
  double f_threshold_px = 1.0;    ///< RANSAC: distance to the epipolar line, pixels
  double h_threshold_px = 3.0;    ///< RANSAC: reprojection error of the homography, pixels
  int inlier_saturation = 50;     ///< inliers at which the count stops lowering the confidence
  int ransac_iterations = 1000;   ///< at most, for each of F and H
  double ransac_confidence = 0.99;
};

/// One image's keypoints, extracted once and matched against many others.
struct Features {
  cv::Size image_size;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  ///< one row per keypoint: CV_8U (SIFT's are integers in 0..255; ORB's are bits)
  size_t size() const { return keypoints.size(); }
};

/// Which model verified the inliers.
enum class MatchModel { None, Fundamental, Homography };

struct MatchResult {
  int tentative = 0;          ///< mutual ratio-test matches
  int inliers = 0;            ///< of the winning model (0 when tentative < min_tentative)
  double confidence = 0.0;    ///< in [0, 1]
  MatchModel model = MatchModel::None;
  cv::Matx33d geometry = cv::Matx33d::zeros();  ///< the winning F (b^T F a = 0) or H (b ~ H a); zero for None
  std::vector<cv::Point2f> points_a, points_b;   ///< the inlier pairs, pixels in a and in b
};

class KeypointMatcher {
 public:
  /// Throws navbench::Error naming the field for a value out of range.
  explicit KeypointMatcher(KeypointMatcherConfig config = {});

  /// Keypoints of an 8-bit greyscale, RGB or RGBA image (RGB order is
  /// irrelevant: it is converted to grey). Thread-safe.
  Features describe(const cv::Mat& image) const;

  /// Matches a against b (their detectors must agree). Thread-safe;
  /// deterministic (OpenCV's RANSAC seeds its own generator). A pair whose
  /// tentative count alone caps its confidence below `min_confidence`
  /// (min(1, tentative / saturation) < min_confidence) skips the geometry
  /// and comes back unverified (confidence 0, no inliers): a caller that
  /// acts only on confidences >= min_confidence loses nothing, and most
  /// pairs clustering meets are such pairs.
  MatchResult match(const Features& a, const Features& b, double min_confidence = 0.0) const;

  const KeypointMatcherConfig& config() const { return config_; }

 private:
  KeypointMatcherConfig config_;
};

/// c = (inliers / tentative) * min(1, inliers / saturation); 0 when tentative
/// < min_tentative. In [0, 1] for 0 <= inliers <= tentative.
double matchConfidence(int tentative, int inliers, const KeypointMatcherConfig& config);

/// matcher.describe(image) of one step's frame (or of it resized with INTER_AREA), shared
/// through `memo` (may be null) with every other caller that describes that
/// frame at this size with this detector and keypoint count.
Features describeShared(const KeypointMatcher& matcher, const cv::Mat& image, FrameMemo* memo);
/// Whether describeShared(matcher, image, memo) would find the keypoints made already.
bool describedShared(const KeypointMatcher& matcher, const cv::Mat& image, const FrameMemo* memo);

/// matcher.match(frame, other, min_confidence) for `frame`, the keypoints of
/// one step's frame (describeShared's), shared through `memo` (may be null)
/// with every other caller that matches the same `other` (compared by value)
/// with these settings: a wrapper and the agent it wraps both match the frame
/// against the goal. The answer is always what match() gives for this
/// min_confidence.
MatchResult matchShared(const KeypointMatcher& matcher, const Features& frame, const Features& other,
                        double min_confidence, FrameMemo* memo);

}  // namespace navbench::perception
