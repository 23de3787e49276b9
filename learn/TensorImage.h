#pragma once
// Images between OpenCV and libtorch: the simulator's frames (cv::Mat) as the
// float tensors a network reads, channels first (C x H x W).
#include <opencv2/core.hpp>
#include <torch/types.h>

namespace navbench::learn {

/// CV_8UC3 RGB (H x W) -> float 3 x H x W in [0, 1] (a copy: the type changes).
torch::Tensor rgbToTensor(const cv::Mat& rgb);

/// CV_32FC1 depth in meters (H x W) -> float 1 x H x W, divided by
/// `max_depth` and clipped to [0, 1] (a copy).
torch::Tensor depthToTensor(const cv::Mat& depth, float max_depth = 10.0f);

/// A view of a continuous CV_32FC1 or CV_32FC3 image as an H x W x C float
/// tensor sharing its memory (no copy): valid only while `image` lives and
/// is not reallocated.
torch::Tensor viewOf(const cv::Mat& image);

/// A float C x H x W tensor (C = 1 or 3) -> CV_32FC(C) H x W image (a copy).
cv::Mat tensorToMat(const torch::Tensor& chw);

/// Throws navbench::Error naming `what` unless `image` is non-empty, of
/// `type` and, when given, of `rows` x `cols`.
void requireImage(const cv::Mat& image, int type, const char* what, int rows = -1, int cols = -1);

}  // namespace navbench::learn
