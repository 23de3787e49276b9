#include "demos/ClickHeatmap.h"

#include "core/Error.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace navbench::demos {

cv::Mat clickHeatmap(const std::vector<agents::Click>& clicks, int width, int height,
                     const agents::DetWorkerConfig& rule) {
  if (width <= 0 || height <= 0) fail("click heat map: size {}x{} is not positive", width, height);
  cv::Mat density = cv::Mat::zeros(height, width, CV_32FC1);
  long long inside = 0;
  for (const agents::Click& c : clicks) {
    const int u = static_cast<int>(std::floor(c.u)), v = static_cast<int>(std::floor(c.v));
    if (u < 0 || v < 0 || u >= width || v >= height) continue;
    density.at<float>(v, u) += 1.0f;
    ++inside;
  }
  const double sigma = width / 40.0;  // ~ the expert's 15 px click noise at 640 px
  cv::GaussianBlur(density, density, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT);
  double peak = 0.0;
  cv::minMaxLoc(density, nullptr, &peak);
  // Square root: the side-edge clicks stay visible next to the central peak.
  cv::Mat scaled;
  if (peak > 0.0) {
    cv::sqrt(density / peak, scaled);
  } else {
    scaled = density;
  }
  cv::Mat grey, bgr, rgb;
  scaled.convertTo(grey, CV_8UC1, 255.0);
  cv::applyColorMap(grey, bgr, cv::COLORMAP_INFERNO);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);

  const int centre = width / 2, band = static_cast<int>(std::lround(rule.turn_band * width));
  const int forward_v = static_cast<int>(std::lround(rule.forward_max_v * height));
  for (int u : {centre - band, centre + band})
    cv::line(rgb, {u, 0}, {u, height - 1}, kHeatmapGuideColor, 1, cv::LINE_8);
  cv::line(rgb, {0, forward_v}, {width - 1, forward_v}, kHeatmapGuideColor, 1, cv::LINE_8);
  const double font = 0.45 * width / 640.0;
  cv::putText(rgb, fmt::format("{} clicks; turn band |u - W/2| <= {:.2g} W; forward above v = {:.2g} H", inside,
                               rule.turn_band, rule.forward_max_v),
              {6, static_cast<int>(std::lround(18 * width / 640.0))}, cv::FONT_HERSHEY_SIMPLEX, font,
              kHeatmapGuideColor, 1, cv::LINE_AA);
  return rgb;
}

}  // namespace navbench::demos
