#pragma once
// Area resampling (each output pixel the coverage-weighted mean of the
// source pixels under its cell) of 8-bit images, bit-identical to
// cv::resize(..., INTER_AREA) and faster where the source is mostly zero,
// as the memory proxy map's view is (unvisited canvas is black). The
// shipped models were trained and recorded on cv::resize's values, so the
// values must not change: the cell weights and the order of the sums follow
// the area rule as OpenCV evaluates it for a non-integral ratio (a row's
// columns first, in float, then the rows), and zero pixels, which add exact
// zeros, are skipped.
#include <opencv2/core.hpp>

namespace navbench::feudalnav {

/// dst = cv::resize(src, size, INTER_AREA), bit for bit. Shrinking 8-bit
/// images of 1, 3 or 4 channels by a non-integral ratio (in either axis)
/// is computed here; anything else is passed to cv::resize.
void areaResize(const cv::Mat& src, cv::Size size, cv::Mat& dst);

}  // namespace navbench::feudalnav
