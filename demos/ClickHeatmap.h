#pragma once
// Where a set's clicks fall in the click frame (`demos stats --heatmap`): a
// density picture for tuning the expert against the Det worker's rule.
#include "agents/DetWorker.h"

#include <opencv2/core.hpp>

#include <vector>

namespace navbench::demos {

/// Colour of the rule's guide lines and the caption (RGB): dimmer than the
/// hottest density colour, so the brightest pixel is always density.
inline const cv::Scalar kHeatmapGuideColor{0, 190, 255};

/// A width x height RGB image (CV_8UC3, RGB order) of click density: clicks
/// (pixels of a width x height frame) accumulated, Gaussian-blurred (sigma
/// width / 40 px), square-root scaled against the peak and colour-mapped with
/// INFERNO (black = none, pale yellow = the peak; brightness grows with
/// density). Drawn over it: the Det rule's turn band u = W/2 +- turn_band W
/// and its forward line v = forward_max_v H, and a caption with the click
/// count. Clicks outside the frame are dropped. Throws navbench::Error for a
/// non-positive size.
cv::Mat clickHeatmap(const std::vector<agents::Click>& clicks, int width, int height,
                     const agents::DetWorkerConfig& rule = {});

}  // namespace navbench::demos
