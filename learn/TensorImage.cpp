#include "learn/TensorImage.h"

#include "core/Error.h"

#include <torch/torch.h>

namespace navbench::learn {

void requireImage(const cv::Mat& image, int type, const char* what, int rows, int cols) {
  if (image.empty() || image.type() != type || (rows >= 0 && image.rows != rows) || (cols >= 0 && image.cols != cols))
    fail("{}: expected a {}x{} image of OpenCV type {}, got {}x{} of type {}", what, rows, cols, type, image.rows,
         image.cols, image.type());
}

torch::Tensor viewOf(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_32F || (image.channels() != 1 && image.channels() != 3) ||
      !image.isContinuous())
    fail("tensor view: needs a continuous CV_32FC1 or CV_32FC3 image, got {}x{} of type {}", image.rows, image.cols,
         image.type());
  return torch::from_blob(image.data, {image.rows, image.cols, image.channels()}, torch::kFloat32);
}

torch::Tensor rgbToTensor(const cv::Mat& rgb) {
  requireImage(rgb, CV_8UC3, "rgb");
  cv::Mat f;
  rgb.convertTo(f, CV_32FC3, 1.0 / 255.0);
  return viewOf(f).permute({2, 0, 1}).contiguous();
}

torch::Tensor depthToTensor(const cv::Mat& depth, float max_depth) {
  requireImage(depth, CV_32FC1, "depth");
  if (!(max_depth > 0.0f)) fail("depth: max_depth must be > 0, got {}", max_depth);
  const cv::Mat d = depth.isContinuous() ? depth : depth.clone();
  return (viewOf(d).permute({2, 0, 1}) / max_depth).clamp(0.0, 1.0).contiguous();
}

cv::Mat tensorToMat(const torch::Tensor& chw) {
  if (chw.dim() != 3 || (chw.size(0) != 1 && chw.size(0) != 3))
    fail("tensor to image: expected C x H x W with C = 1 or 3, got {} dimensions", chw.dim());
  const torch::Tensor hwc = chw.to(torch::kFloat32).permute({1, 2, 0}).contiguous().cpu();
  const int c = static_cast<int>(hwc.size(2));
  cv::Mat out(static_cast<int>(hwc.size(0)), static_cast<int>(hwc.size(1)), CV_32FC(c));
  std::memcpy(out.data, hwc.data_ptr<float>(), out.total() * out.elemSize());
  return out;
}

}  // namespace navbench::learn
