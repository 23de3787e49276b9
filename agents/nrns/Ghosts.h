#pragma once
// NRNS's ghost nodes and their validity, from the agent's own depth only.
// A ghost is a place 1 m ahead at 0, +-15, +-30, +-45 and +-60 degrees (plus
// the turn-around) that the graph may explore next. NRNS labels a direction
// valid when, on an egocentric map of the 100-150 cm wall band, the walking
// distance to the point 6 m out is under 1.05 times the obstacle-free one, or
// to the point 2 m out under 1.025 times; directions beyond +-55 degrees are
// checked at +-55 (the map's view). NRNS's code also asks the simulator's
// navmesh (ground truth); that is not done here.
//
// Deviation: NRNS compares fast-marching distances with straight lines; here
// they are compared with fast marching on an empty map (agents/GridDistance.h),
// so the method's small directional bias cancels.
#include "sim/Renderer.h"

#include <opencv2/core.hpp>

#include <vector>

namespace navbench::nrns {

/// The egocentric map's cells.
enum : uint8_t { kUnseen = 0, kSeen = 1, kObstacle = 2 };

/// A depth point falls in `cell`: an obstacle wins over seen floor.
inline void markCell(uint8_t& cell, bool obstacle) {
  if (obstacle) {
    cell = kObstacle;
  } else if (cell == kUnseen) {
    cell = kSeen;
  }
}

struct EgoMapConfig {
  float cell_m = 0.05f;       ///< NRNS: 5 cm
  int size = 240;             ///< cells a side (12 m); the agent at the centre, facing row 0
  float min_height_m = 1.0f;  ///< above the feet: the wall band NRNS's labels use
  float max_height_m = 1.5f;
  float max_depth_m = 10.0f;  ///< farther samples are dropped
  int sample_width = 160, sample_height = 120;  ///< depth pixels read (their centres)
  float camera_height_m = 1.25f;
  sim::CameraSpec camera;     ///< the depth image's field of view (its size is the image's)
};

/// Projects `depth` (CV_32FC1 meters along the optical axis, 0 = nothing)
/// into an egocentric map (CV_8U, EgoMapConfig::size square; row 0 ahead,
/// column size-1 right): kObstacle where a point falls in the height band,
/// kSeen where a point falls elsewhere, kUnseen otherwise. Throws
/// navbench::Error for a non-float image.
cv::Mat egocentricMap(const cv::Mat& depth, const EgoMapConfig& config);

struct GhostConfig {
  float distance_m = 1.0f;
  std::vector<float> angles_deg = {0, 15, -15, 30, -30, 45, -45, 60, -60};  ///< positive: left
  bool turnaround = true;          ///< a ghost 1 m behind, always valid (where the agent came from)
  float check_limit_deg = 55.0f;   ///< directions beyond are checked at this angle
  float body_radius_m = 0.1f;      ///< obstacles grow by it before planning
  float far_m = 6.0f, far_ratio = 1.05f;
  float near_m = 2.0f, near_ratio = 1.025f;
};

struct Ghost {
  float angle_rad = 0.0f;  ///< relative to the heading, positive left
  float distance_m = 1.0f;
  bool valid = false;
  float far_ratio = 0.0f, near_ratio = 0.0f;  ///< walking / obstacle-free distance (inf: no way)
};

/// The ghosts of one node from its egocentric map (egocentricMap's layout).
std::vector<Ghost> ghostsOf(const cv::Mat& egomap, float cell_m, const GhostConfig& config);

}  // namespace navbench::nrns
