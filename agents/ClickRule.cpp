#include "agents/ClickRule.h"

#include "agents/CameraModel.h"
#include "core/SeededRng.h"

#include <algorithm>
#include <cmath>

namespace navbench::agents {

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

/// Standard normal from two uniforms (Box-Muller): the same on every platform.
double gaussian(std::mt19937_64& rng) {
  const double u1 = std::max(uniform01(rng), 1e-300), u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

/// The point `s` meters along `path` (its end when shorter).
Eigen::Vector3f along(const std::vector<Eigen::Vector3f>& path, double s) {
  for (size_t i = 1; i < path.size(); ++i) {
    const double leg = (path[i] - path[i - 1]).norm();
    if (s <= leg) return path[i - 1] + (path[i] - path[i - 1]) * static_cast<float>(leg > 0 ? s / leg : 0.0);
    s -= leg;
  }
  return path.back();
}

}  // namespace

Click pathClick(const std::vector<Eigen::Vector3f>& path, const sim::Pose& pose, float camera_height,
                const cv::Mat& depth, const ClickRuleConfig& c, std::mt19937_64& rng, bool* visible_point) {
  const sim::CameraSpec& cam = c.click_camera;
  const double sx = static_cast<double>(depth.cols) / cam.width, sy = static_cast<double>(depth.rows) / cam.height;
  double s = uniform(rng, c.min_ahead, c.max_ahead);
  const double eye = uniform(rng, c.min_eye, c.max_eye);
  // A teleoperator clicks where it can walk straight: past the path's first
  // bend the chord cuts the corner (or runs over a low table) and the Det
  // step towards it bumps.
  if (c.first_leg && path.size() > 1) s = std::min(s, std::max<double>((path[1] - path[0]).norm(), c.min_leg));
  Click click{0.5 * cam.width, 0.5 * cam.height};
  bool visible = false, side = false;
  double side_sign = 1.0;
  for (int attempt = 0; attempt < 8 && !path.empty(); ++attempt, s *= 0.7) {
    const Eigen::Vector3f p = along(path, s);
    const Eigen::Vector3f lifted(p.x(), p.y() + static_cast<float>(eye), p.z());
    const Projection q = project(lifted, pose, camera_height, cam);
    if (!q.inImage(cam.width, cam.height)) {
      // Off the field of view: turn towards it (the side the point is on).
      side_sign = rightOfHeading(pose, lifted) ? 1.0 : -1.0;
      side = true;
      break;
    }
    const int u = std::clamp(static_cast<int>(q.u * sx), 0, depth.cols - 1);
    const int v = std::clamp(static_cast<int>(q.v * sy), 0, depth.rows - 1);
    const float at = depth.at<float>(v, u);
    if (at <= 0.0f || at >= q.z - c.visibility_slack) {
      click = {q.u, q.v};
      visible = true;
      break;
    }
  }
  if (!visible) {
    if (!side) side_sign = 1.0;  // nothing visible ahead: turn right and look again
    click = {side_sign > 0 ? 0.85 * cam.width : 0.15 * cam.width, 0.5 * cam.height};
  }
  if (visible_point) *visible_point = visible;
  click.u = std::clamp(click.u + c.noise_px * gaussian(rng), 0.0, cam.width - 1.0);
  click.v = std::clamp(click.v + c.noise_px * gaussian(rng), 0.0, cam.height - 1.0);
  return click;
}

}  // namespace navbench::agents
