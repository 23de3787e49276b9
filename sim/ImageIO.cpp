#include "sim/ImageIO.h"

#include "core/Error.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <fstream>
#include <string>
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

void writeNpy(const std::string& path, const cv::Mat& image) {
  if (!image.isContinuous() || (image.depth() != CV_8U && image.depth() != CV_32F) || image.channels() > 4)
    fail("writeNpy '{}': want a continuous 8-bit or float image, got type {}", path, image.type());
  static_assert(sizeof(float) == 4, "float32");
  std::string shape = std::to_string(image.rows) + ", " + std::to_string(image.cols);
  if (image.channels() > 1) shape += ", " + std::to_string(image.channels());
  std::string header = "{'descr': '" + std::string(image.depth() == CV_8U ? "|u1" : "<f4") +
                       "', 'fortran_order': False, 'shape': (" + shape + "), }";
  // Format 1.0: magic, version, a 2-byte header length; header padded with
  // spaces and a newline so the data starts on a 64-byte boundary.
  const size_t unpadded = 10 + header.size() + 1;
  header += std::string((64 - unpadded % 64) % 64, ' ') + "\n";
  std::ofstream out(path, std::ios::binary);
  const uint16_t len = static_cast<uint16_t>(header.size());
  out.write("\x93NUMPY\x01\x00", 8);
  out.put(static_cast<char>(len & 0xff));
  out.put(static_cast<char>(len >> 8));
  out << header;
  out.write(reinterpret_cast<const char*>(image.data), static_cast<std::streamsize>(image.total() * image.elemSize()));
  if (!out) fail("cannot write '{}'", path);
}

}  // namespace navbench::sim
