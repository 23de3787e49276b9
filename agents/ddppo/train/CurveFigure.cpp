#include "agents/ddppo/train/CurveFigure.h"
#include "agents/ddppo/train/LearningCurve.h"

#include "core/Error.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>

namespace navbench::ddppo {

cv::Mat drawCurve(const std::string& model_dir, const std::string& caption) {
  const std::filesystem::path path = std::filesystem::path(model_dir) / "curve.csv";
  if (!std::filesystem::exists(path)) fail("'{}': no learning curve there", path.string());
  const std::vector<CurveRow> pts = readCurve(path);
  if (pts.empty()) fail("'{}': the curve has no rows yet", path.string());
  const int w = 720, h = 420, left = 60, right = 20, top = 30, bottom = 80;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const double max_steps = std::max(1.0, static_cast<double>(pts.back().steps)) / 1e6;
  double max_y = 0.05;
  for (const CurveRow& p : pts) max_y = std::max({max_y, p.success, p.spl, p.train_success});
  max_y = std::min(1.0, std::ceil(max_y * 10.0 + 0.5) / 10.0);
  auto at = [&](double steps, double y) {
    return cv::Point(left + static_cast<int>((w - left - right) * (steps / 1e6) / max_steps),
                     h - bottom - static_cast<int>((h - top - bottom) * y / max_y));
  };
  const cv::Scalar axis(0, 0, 0), grid(225, 225, 225);
  for (int i = 0; i <= 5; ++i) {
    const double y = max_y * i / 5.0;
    cv::line(img, at(0, y), at(max_steps * 1e6, y), grid, 1);
    cv::putText(img, fmt::format("{:.0f}%", 100 * y), at(0, y) + cv::Point(-45, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1,
                cv::LINE_AA);
    const double x = max_steps * 1e6 * i / 5.0;
    cv::putText(img, fmt::format(max_steps < 5.0 ? "{:.2f}M" : "{:.1f}M", x / 1e6), at(x, 0) + cv::Point(-12, 16),
                cv::FONT_HERSHEY_SIMPLEX, 0.4,
                axis, 1, cv::LINE_AA);
  }
  cv::line(img, at(0, 0), at(max_steps * 1e6, 0), axis, 1);
  cv::line(img, at(0, 0), at(0, max_y), axis, 1);
  struct Series {
    double CurveRow::*field;
    cv::Scalar color;
    const char* name;
  };
  const Series series[] = {{&CurveRow::success, cv::Scalar(200, 80, 20), "validation success"},
                           {&CurveRow::spl, cv::Scalar(40, 150, 40), "validation SPL (x 100)"},
                           {&CurveRow::train_success, cv::Scalar(150, 150, 150), "training success (last 100)"}};
  for (size_t s = 0; s < 3; ++s) {
    for (size_t i = 0; i < pts.size(); ++i) {
      const cv::Point q = at(static_cast<double>(pts[i].steps), pts[i].*(series[s].field));
      cv::circle(img, q, 3, series[s].color, cv::FILLED, cv::LINE_AA);
      if (i > 0) cv::line(img, at(static_cast<double>(pts[i - 1].steps), pts[i - 1].*(series[s].field)), q, series[s].color, 2, cv::LINE_AA);
    }
    cv::putText(img, series[s].name, {left + 10 + 200 * static_cast<int>(s), 20}, cv::FONT_HERSHEY_SIMPLEX, 0.42,
                series[s].color, 1, cv::LINE_AA);
  }
  cv::putText(img, "environment steps", {w / 2 - 60, h - bottom + 34}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1,
              cv::LINE_AA);
  cv::putText(img, caption, {10, h - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  cv::cvtColor(img, img, cv::COLOR_RGB2BGR);  // the colours above are RGB
  return img;
}

}  // namespace navbench::ddppo
