#include "scenes/TopDown.h"

#include "core/Error.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace navbench::scenes {
namespace {

struct Tri {
  cv::Point pts[3];
  float y;  // mean height, for painter's order
  cv::Vec3b color;
  bool vertical;
};

float autoFloor(const sim::Scene& scene) {
  // Area-weighted histogram of upward-facing triangles in 5 cm bins.
  std::map<int, std::pair<double, double>> area;  // bin -> (area, area * y)
  for (const auto& m : scene.meshes) {
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Eigen::Vector3f& a = m.positions[m.indices[t]];
      const Eigen::Vector3f n = (m.positions[m.indices[t + 1]] - a).cross(m.positions[m.indices[t + 2]] - a);
      const double len = n.norm();
      if (len <= 0 || std::fabs(n.y()) / len < 0.9) continue;
      const float y = (a.y() + m.positions[m.indices[t + 1]].y() + m.positions[m.indices[t + 2]].y()) / 3.0f;
      auto& bin = area[static_cast<int>(std::floor(y / 0.05f))];
      bin.first += len * 0.5;
      bin.second += len * 0.5 * y;
    }
  }
  if (area.empty()) return scene.bounds().min.y();
  auto best = std::max_element(area.begin(), area.end(), [](const auto& a, const auto& b) { return a.second.first < b.second.first; });
  return static_cast<float>(best->second.second / best->second.first);
}

}  // namespace

TopDownMap renderTopDown(const sim::Scene& scene, const TopDownOptions& opt) {
  if (!(opt.meters_per_pixel > 0) || !std::isfinite(opt.meters_per_pixel)) fail("top-down map: meters_per_pixel must be > 0, got {}", opt.meters_per_pixel);
  if (scene.triangleCount() == 0) fail("top-down map: scene '{}' has no triangles", scene.name);
  const sim::Aabb b = scene.bounds();
  TopDownMap map;
  map.floor_y = std::isfinite(opt.floor_y) ? opt.floor_y : autoFloor(scene);
  TopDownTransform& tf = map.transform;
  tf.meters_per_pixel = opt.meters_per_pixel;
  const float span = std::max(b.size().x(), b.size().z()) + 2 * opt.margin_m;
  if (span / tf.meters_per_pixel > opt.max_pixels) tf.meters_per_pixel = span / opt.max_pixels;
  tf.x0 = b.min.x() - opt.margin_m;
  tf.z0 = b.min.z() - opt.margin_m;
  tf.width = std::max(1, static_cast<int>(std::ceil((b.size().x() + 2 * opt.margin_m) / tf.meters_per_pixel)));
  tf.height = std::max(1, static_cast<int>(std::ceil((b.size().z() + 2 * opt.margin_m) / tf.meters_per_pixel)));
  map.rgb = cv::Mat(tf.height, tf.width, CV_8UC3, cv::Scalar(250, 250, 250));

  // Mean colour of each material (texture mean x base colour).
  std::vector<cv::Vec3f> mat_color(scene.materials.size(), cv::Vec3f(200, 200, 200));
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const sim::Material& m = scene.materials[i];
    cv::Scalar c(255, 255, 255);
    if (m.texture >= 0) c = cv::mean(scene.textures[static_cast<size_t>(m.texture)].rgb);
    mat_color[i] = cv::Vec3f(static_cast<float>(c[0] * m.base_color.x()), static_cast<float>(c[1] * m.base_color.y()),
                             static_cast<float>(c[2] * m.base_color.z()));
  }

  const float cut = map.floor_y + opt.cut_height;
  const float shift = 16.0f;  // sub-pixel precision for cv::fillConvexPoly
  std::vector<Tri> tris;
  for (const auto& m : scene.meshes) {
    const cv::Vec3f base = m.material >= 0 ? mat_color[static_cast<size_t>(m.material)] : cv::Vec3f(200, 200, 200);
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Eigen::Vector3f& p0 = m.positions[m.indices[t]];
      const Eigen::Vector3f& p1 = m.positions[m.indices[t + 1]];
      const Eigen::Vector3f& p2 = m.positions[m.indices[t + 2]];
      if (std::min({p0.y(), p1.y(), p2.y()}) > cut) continue;
      const Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
      const float len = n.norm();
      if (len <= 0) continue;
      const float ny = n.y() / len;
      if (ny < -0.3f) continue;  // ceilings and undersides are not seen from above
      Tri tri;
      tri.vertical = ny < 0.3f;
      tri.y = (p0.y() + p1.y() + p2.y()) / 3.0f;
      const float above = tri.y - map.floor_y;
      cv::Vec3f c = base;
      if (tri.vertical) {
        c = cv::Vec3f(40, 40, 48);
      } else if (above > 0.1f) {
        // Obstacles: the material colour darkened and pulled to grey with height.
        const float k = std::clamp(0.75f - 0.25f * above, 0.3f, 0.7f);
        c = (c * 0.5f + cv::Vec3f(90, 80, 80) * 0.5f) * k;
      } else {
        c = c * 0.5f + cv::Vec3f(255, 255, 255) * 0.5f;  // floors: light, keeps the room's hue
      }
      tri.color = cv::Vec3b(cv::saturate_cast<uint8_t>(c[0]), cv::saturate_cast<uint8_t>(c[1]), cv::saturate_cast<uint8_t>(c[2]));
      const Eigen::Vector3f* ps[3] = {&p0, &p1, &p2};
      for (int k = 0; k < 3; ++k) {
        const cv::Point2f px = tf.toPixel(*ps[k]);
        tri.pts[k] = cv::Point(static_cast<int>(std::lround(px.x * shift)), static_cast<int>(std::lround(px.y * shift)));
      }
      tris.push_back(tri);
    }
  }
  // Painter's order: low surfaces first, vertical faces (walls) last on top.
  std::stable_sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& b) {
    if (a.vertical != b.vertical) return !a.vertical;
    return a.y < b.y;
  });
  const int line_px = std::max(1, static_cast<int>(std::lround(0.05f / tf.meters_per_pixel)));
  for (const Tri& t : tris) {
    const cv::Scalar col(t.color[0], t.color[1], t.color[2]);
    if (t.vertical) {
      for (int k = 0; k < 3; ++k) cv::line(map.rgb, t.pts[k], t.pts[(k + 1) % 3], col, line_px, cv::LINE_8, 4);
    } else {
      cv::fillConvexPoly(map.rgb, t.pts, 3, col, cv::LINE_8, 4);
    }
  }
  return map;
}

void drawPoint(TopDownMap& map, const Eigen::Vector3f& p, const cv::Scalar& rgb, int radius_px) {
  const cv::Point2f px = map.transform.toPixel(p);
  cv::circle(map.rgb, cv::Point(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y))), radius_px, rgb, -1, cv::LINE_AA);
}

void drawHeading(TopDownMap& map, const Eigen::Vector3f& p, float yaw, const cv::Scalar& rgb, float length_m) {
  // Habitat: yaw 0 looks along -Z; positive yaw turns left (towards -X).
  const Eigen::Vector3f tip = p + length_m * Eigen::Vector3f(-std::sin(yaw), 0, -std::cos(yaw));
  const cv::Point2f a = map.transform.toPixel(p), b = map.transform.toPixel(tip);
  cv::arrowedLine(map.rgb, a, b, rgb, 2, cv::LINE_AA, 0, 0.3);
}

void drawPolyline(TopDownMap& map, const std::vector<Eigen::Vector3f>& points, const cv::Scalar& rgb, int thickness_px) {
  for (size_t i = 1; i < points.size(); ++i) {
    cv::line(map.rgb, map.transform.toPixel(points[i - 1]), map.transform.toPixel(points[i]), rgb, thickness_px, cv::LINE_AA);
  }
}

void blendMask(TopDownMap& map, const cv::Mat& mask, const cv::Scalar& rgb, float alpha) {
  if (mask.size() != map.rgb.size() || mask.type() != CV_8UC1) fail("top-down overlay: mask must be CV_8UC1 of the map's size");
  cv::Mat color(map.rgb.size(), CV_8UC3, rgb);
  cv::Mat blended;
  cv::addWeighted(map.rgb, 1.0 - alpha, color, alpha, 0.0, blended);
  blended.copyTo(map.rgb, mask);
}

}  // namespace navbench::scenes
