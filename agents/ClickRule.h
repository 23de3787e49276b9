#pragma once
// The point-click rule of the demonstrations' teleoperator, given the
// geodesic path ahead: the point s ~ U[min_ahead, max_ahead] m along the
// path, lifted to eye level (min_eye-max_eye m above the floor) and
// projected into the click camera's frame; s stops at the path's first bend
// (at least min_leg ahead), where a walker could still go straight; the
// point must be visible (depth at the pixel >= its distance -
// visibility_slack), else s shrinks; off the field of view the click goes to
// the side edge (0.15 W or 0.85 W, mid height). Seeded Gaussian noise
// (noise_px) is added. The click expert (demos/ClickExpert.h) clicks with it,
// and FeudalNav's waypoint oracle (noise 0) replaces WayNet with it.
#include "agents/DetWorker.h"
#include "sim/Pose.h"
#include "sim/Renderer.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <random>
#include <vector>

namespace navbench::agents {

struct ClickRuleConfig {
  float min_ahead = 2.0f, max_ahead = 4.0f;   ///< meters along the path to the clicked point
  float min_eye = 1.0f, max_eye = 1.4f;       ///< meters above the floor of the clicked point
  bool first_leg = true;                      ///< clicked point no farther than the path's first bend
  float min_leg = 1.0f;                       ///< meters: ... unless that bend is nearer than this
  float visibility_slack = 0.3f;              ///< meters: depth at the pixel >= distance - this
  double noise_px = 15.0;                     ///< sigma of the click noise at 640x480
  sim::CameraSpec click_camera;               ///< the frame clicks are made in (the protocol's 640x480, HFOV 120)
};

/// The click for the current view (`depth` of any size, meters): see the
/// file comment. `path` is the geodesic path from the agent onward (empty:
/// the centre, plus noise). Draws from `rng` in a fixed order (s, eye, then
/// the noise), so a seeded rule is reproducible. `visible_point`
/// (optional): whether a path point was visible.
Click pathClick(const std::vector<Eigen::Vector3f>& path, const sim::Pose& pose, float camera_height,
                const cv::Mat& depth, const ClickRuleConfig& config, std::mt19937_64& rng,
                bool* visible_point = nullptr);

}  // namespace navbench::agents
