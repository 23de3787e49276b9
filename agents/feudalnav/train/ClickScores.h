#pragma once
// How well a predicted click stands in for the expert's, on held-out
// decisions (WayNet's figures, and the constant-click baselines beside them):
//  - pixel error at 640 x 480;
//  - the fraction within kWithinPixels;
//  - action agreement: the Det rule (agents/DetWorker.h) applied to the
//    predicted click on the decision's depth gives the actions it gives for
//    the expert's click on the same depth (turn and forward alike).
// Torch-free.
#include "agents/DetWorker.h"

#include <opencv2/core.hpp>

#include <cstddef>

namespace navbench::feudalnav {

inline constexpr double kWithinPixels = 48.0;

class ClickTally {
 public:
  /// Clicks in 640 x 480 pixels; `depth` (CV_32FC1, meters) of any size:
  /// the clicks are scaled to it for the Det rule.
  void add(const agents::Click& predicted, const agents::Click& expert, const cv::Mat& depth);
  size_t count() const { return n_; }
  /// NaN with nothing added.
  double meanPixelError() const;
  double withinFraction() const;
  double actionAgreement() const;

 private:
  size_t n_ = 0;
  double error_sum_ = 0.0, within_ = 0.0, agree_ = 0.0;
};

}  // namespace navbench::feudalnav
