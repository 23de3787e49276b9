#pragma once
// A CPU top-down map of a scene: an orthographic raster of the triangles seen
// from above. Floors keep their material colour (texture mean x base colour);
// surfaces above the floor (furniture tops) are darkened with height; walls
// and other vertical faces are drawn dark; ceilings and anything above
// `cut_height` are left out. The world<->pixel transform and the drawing
// helpers let other tools overlay navigable area, trajectories, start/goal.
//
// Image axes: pixel x grows with world +x, pixel y grows with world +z, so
// world -Z (the agent's yaw-0 heading) points up in the image.
#include "sim/Scene.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <limits>
#include <vector>

namespace navbench::scenes {

/// Maps the floor plane (x, z in meters) to pixels and back.
struct TopDownTransform {
  float x0 = 0, z0 = 0;              ///< world point at the top-left pixel corner
  float meters_per_pixel = 0.02f;
  int width = 0, height = 0;         ///< image size, pixels

  /// Pixel coordinates (sub-pixel; pixel centres at +0.5) of world (x, z).
  cv::Point2f toPixel(float x, float z) const {
    return {(x - x0) / meters_per_pixel, (z - z0) / meters_per_pixel};
  }
  cv::Point2f toPixel(const Eigen::Vector3f& p) const { return toPixel(p.x(), p.z()); }
  /// World (x, z) of a pixel position.
  Eigen::Vector2f toWorld(const cv::Point2f& px) const {
    return {x0 + px.x * meters_per_pixel, z0 + px.y * meters_per_pixel};
  }
};

struct TopDownOptions {
  float meters_per_pixel = 0.02f;  ///< > 0
  float margin_m = 0.3f;           ///< border around the scene bounds
  /// Floor height (meters); NaN = found automatically as the height holding
  /// the most upward-facing area.
  float floor_y = std::numeric_limits<float>::quiet_NaN();
  float cut_height = 2.0f;         ///< triangles entirely above floor_y + this are dropped (ceilings)
  int max_pixels = 4096;           ///< the larger image side is capped at this (resolution coarsened)
};

/// A top-down map: RGB image (CV_8UC3, RGB order) with its transform.
struct TopDownMap {
  cv::Mat rgb;
  TopDownTransform transform;
  float floor_y = 0;  ///< the floor height used, meters
};

/// Rasterises `scene` from above. Throws navbench::Error for an empty scene or
/// bad options.
TopDownMap renderTopDown(const sim::Scene& scene, const TopDownOptions& options = {});

/// Draws a filled dot at world point `p` (x, z used), radius in pixels; rgb colour.
void drawPoint(TopDownMap& map, const Eigen::Vector3f& p, const cv::Scalar& rgb, int radius_px = 4);
/// Draws an arrow from `p` along heading `yaw` (radians; 0 = -Z, positive turns left, as Habitat).
void drawHeading(TopDownMap& map, const Eigen::Vector3f& p, float yaw, const cv::Scalar& rgb, float length_m = 0.5f);
/// Draws a polyline through world points (x, z used).
void drawPolyline(TopDownMap& map, const std::vector<Eigen::Vector3f>& points, const cv::Scalar& rgb, int thickness_px = 2);
/// Blends `rgb` over the pixels where `mask` (CV_8UC1, map size) is non-zero.
void blendMask(TopDownMap& map, const cv::Mat& mask, const cv::Scalar& rgb, float alpha = 0.4f);

}  // namespace navbench::scenes
