#include "sim/ImageIO.h"

#include "core/Error.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace navbench::sim {

void writePng(const std::string& path, const cv::Mat& image) {
  cv::Mat out;
  if (image.channels() == 3) {
    cv::cvtColor(image, out, cv::COLOR_RGB2BGR);
  } else {
    out = image;
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, out);
  } catch (const cv::Exception& e) {
    fail("cannot write image '{}': {}", path, e.what());
  }
  if (!ok) fail("cannot write image '{}'", path);
}

cv::Mat colorizeDepth(const cv::Mat& depth, float max_depth) {
  NAVBENCH_ASSERT(depth.type() == CV_32FC1);
  if (max_depth <= 0.0f) {
    std::vector<float> values;
    values.reserve(depth.total());
    for (int r = 0; r < depth.rows; ++r) {
      const float* row = depth.ptr<float>(r);
      for (int c = 0; c < depth.cols; ++c) {
        if (row[c] > 0.0f) values.push_back(row[c]);
      }
    }
    if (values.empty()) {
      max_depth = 1.0f;
    } else {
      auto nth = values.begin() + static_cast<long>(values.size() * 0.99);
      std::nth_element(values.begin(), nth, values.end());
      max_depth = std::max(*nth, 1e-3f);
    }
  }
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8UC1, 255.0 / max_depth);
  cv::Mat bgr;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
  bgr.setTo(cv::Scalar(0, 0, 0), depth <= 0.0f);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat readRgb(const std::string& path) {
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) fail("cannot read image '{}' (missing or not an image)", path);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace navbench::sim
