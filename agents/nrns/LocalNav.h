#pragma once
// NRNS's local navigation: an occupancy map of the episode built from depth
// and the agent's pose (NRNS reads odometry: the agent uses pose), and a
// planner that walks to a point on it by fast marching. NRNS uses it to
// backtrack to an explored node and for the last mile to the goal (25-150 cm
// obstacles grown by a disk of 2 cells; turn when the heading is more than
// 10 degrees off, else step; done within 15 cm).
#include "core/Protocol.h"
#include "sim/Observation.h"
#include "sim/Pose.h"
#include "sim/Renderer.h"

#include <opencv2/core.hpp>

namespace navbench::nrns {

struct LocalMapConfig {
  float cell_m = 0.05f;
  int size = 480;              ///< cells a side (24 m), centred on the first pose
  float min_height_m = 0.25f;  ///< obstacle band above the feet (NRNS's last mile)
  float max_height_m = 1.5f;
  float max_depth_m = 6.0f;
  int sample_width = 160, sample_height = 120;
  int grow_cells = 2;          ///< obstacles grow by a disk of this radius
  float camera_height_m = kProtocol.camera_height_m;
  sim::CameraSpec camera;      ///< field of view (its size is the image's)
};

/// Cells: kUnseen, kSeen or kObstacle (Ghosts.h's values).
class LocalMap {
 public:
  explicit LocalMap(LocalMapConfig config = {});
  /// Forgets everything; the next add() centres the map on its pose.
  void reset();
  /// Adds `depth` (CV_32FC1 meters, 0 = nothing) seen from `pose`. Throws
  /// navbench::Error for a non-float image or a non-finite pose.
  void add(const cv::Mat& depth, const sim::Pose& pose);
  /// The cell of world point (x, z); may lie outside the map.
  cv::Point cellOf(const Eigen::Vector3f& p) const;
  /// CV_8U: nonzero where the body may stand (unseen counts as free), over
  /// the whole map or the cells of `window` (clipped to the map).
  cv::Mat passable() const;
  cv::Mat passable(cv::Rect window) const;
  const cv::Mat& cells() const { return cells_; }
  const LocalMapConfig& config() const { return config_; }

 private:
  LocalMapConfig config_;
  cv::Mat cells_;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  bool centred_ = false;
};

struct PlannerConfig {
  float turn_threshold_deg = 10.0f;  ///< turn when the heading is this far off
  float arrive_m = 0.15f;            ///< done within this of the target
  float lookahead_m = 0.25f;         ///< aim at the point this far down the path
  /// Plans on the map's window around the agent and the target, this much
  /// beyond both (a detour farther out is not found): fast marching on
  /// the whole 480 x 480 map every step cost more than the agent's budget.
  float window_margin_m = 3.0f;
};

/// One planning step: the action that walks from `pose` towards `target` on
/// `map` (STOP when within arrive_m, or when the target cannot be reached).
sim::Action planStep(const LocalMap& map, const sim::Pose& pose, const Eigen::Vector3f& target,
                     const PlannerConfig& config = {});

}  // namespace navbench::nrns
