#pragma once
// Grid-based motion statistics (GMS; Bian et al., CVPR 2017): a filter of
// putative keypoint matches by their neighbours' agreement. A true match's
// neighbourhood moves with it, so the 3x3 block of grid cells around it in
// image a sends many matches to the same-offset block around its cell in
// image b; a false match's block sends few. For each cell of a, the cell of b
// that receives most of its matches is its candidate; the pair is kept when
// the block score S (matches from the 3x3 block of a into the same-offset
// block of b) exceeds alpha * sqrt(n), n the mean number of matches per cell
// of that block of a. Matches in a kept cell pair are inliers. The grid of a
// is also shifted by half a cell in x, y and both, so a motion across a cell
// border is not split; a match kept by any shift is kept. Translation and
// scale change within a cell, as between neighbouring frames or a goal
// seen from a little nearer; no rotation or scale search (the camera stays
// upright, and the goal check compares views at nearly one scale).
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace navbench::perception {

struct GmsConfig {
  int grid = 20;        ///< cells per side of either image
  double alpha = 6.0;   ///< the paper's threshold factor
};

/// One flag per match (pa[k] in an image of size sa, pb[k] in one of size
/// sb): 1 where GMS keeps it. Throws navbench::Error for unequal lists, an
/// empty image size or a grid below 2.
std::vector<uint8_t> gmsInliers(const std::vector<cv::Point2f>& pa, cv::Size sa, const std::vector<cv::Point2f>& pb,
                                cv::Size sb, const GmsConfig& config = {});

}  // namespace navbench::perception
