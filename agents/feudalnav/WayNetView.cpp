#include "agents/feudalnav/WayNetView.h"

#include "agents/feudalnav/AreaResize.h"
#include "core/Error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace navbench::feudalnav {

namespace {
constexpr float kMaxDepth = 10.0f;
float depthInput(float meters) { return std::clamp(meters / kMaxDepth, 0.0f, 1.0f); }
}  // namespace

void packWayNetInput(WayNetInput input, const float* const* frames, const cv::Mat& view, int width, int height,
                     float* out) {
  const size_t plane = static_cast<size_t>(width) * static_cast<size_t>(height);
  const bool depth = wayNetUsesDepth(input);
  for (int f = 0; f < wayNetFrames(input); ++f) {
    const float* frame = frames[f];
    out = std::copy(frame, frame + 3 * plane, out);
    if (depth) out = std::transform(frame + 3 * plane, frame + 4 * plane, out, depthInput);
  }
  if (!wayNetUsesMap(input)) return;
  if (view.type() != CV_8UC3 || view.cols != width || view.rows != height || !view.isContinuous())
    fail("waynet: the map view must be a continuous {}x{} CV_8UC3 image", width, height);
  const uint8_t* v = view.ptr<uint8_t>();
  for (int c = 0; c < 3; ++c)
    for (size_t p = 0; p < plane; ++p) *out++ = static_cast<float>(v[3 * p + static_cast<size_t>(c)]) / 255.0f;
}

void mapView(const MemoryProxyMap& map, const Eigen::Vector2f& location, const WayNetPreset& preset, cv::Mat& crop,
             cv::Mat& out) {
  // cv::resize's values, skipping the black, read off the canvas itself where the view lies on it.
  areaResize(map.cropView(location, preset.crop_width, preset.crop_height, crop), cv::Size(preset.width, preset.height),
             out);
}

void packWorkerDepth(const float* depth, int width, int height, const WorkerPreset& preset, float* out) {
  const cv::Mat in(height, width, CV_32FC1, const_cast<float*>(depth));
  cv::Mat small(preset.depth_height, preset.depth_width, CV_32FC1, out);
  cv::resize(in, small, small.size(), 0, 0, cv::INTER_AREA);
  NAVBENCH_ASSERT(small.data == reinterpret_cast<uchar*>(out));  // resized into `out` itself
  for (int i = 0; i < preset.depth_width * preset.depth_height; ++i) out[i] = depthInput(out[i]);
}

void frameFromImages(const cv::Mat& rgb, const cv::Mat& depth, int width, int height, float* out) {
  if (rgb.type() != CV_8UC3 || depth.type() != CV_32FC1 || rgb.size() != depth.size())
    fail("feudalnav: expected CV_8UC3 RGB and CV_32FC1 depth of one size, got types {} and {}", rgb.type(),
         depth.type());
  cv::Mat small_rgb, small_depth;
  areaResize(rgb, cv::Size(width, height), small_rgb);
  cv::resize(depth, small_depth, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
  const size_t plane = static_cast<size_t>(width) * static_cast<size_t>(height);
  for (int y = 0; y < height; ++y) {
    const cv::Vec3b* row = small_rgb.ptr<cv::Vec3b>(y);
    const float* d = small_depth.ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      const size_t p = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
      for (int c = 0; c < 3; ++c) out[static_cast<size_t>(c) * plane + p] = static_cast<float>(row[x][c]) / 255.0f;
      out[3 * plane + p] = d[x];
    }
  }
}

}  // namespace navbench::feudalnav
