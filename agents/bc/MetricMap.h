#pragma once
// The egocentric occupancy map of the BC ResNet + Metric Map baseline, as
// NRNS builds it: depth back-projected with the ground-truth pose into an
// allocentric grid of the episode, then cut around the agent, heading up.
//  - A depth sample whose point lies within [min_height, max_height] above
//    the feet marks its cell occupied; one below min_height (the floor) marks
//    it free. Each image column also clears the floor along its ray up to
//    its nearest obstacle (or its farthest floor point): sparse far floor
//    samples would leave holes. Occupied wins over free.
//  - The allocentric grid (extent_cells square at cell_m) is centred on the
//    episode's first pose; points beyond it are dropped.
//  - depth is read at sample_width x sample_height pixel centres of whatever
//    size it has, so a 640x480 frame and a 160x120 render give the same map.
// Torch-free: the agent and its trainer share it.
#include "core/Protocol.h"
#include "sim/Pose.h"
#include "sim/Renderer.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace navbench::bc {

/// Cell states of the egocentric map.
enum : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct MetricMapConfig {
  int size = 240;           ///< egocentric map cells per side (NRNS: 240)
  float cell_m = 0.05f;     ///< meters per cell (NRNS: 5 cm)
  int extent_cells = 1024;  ///< allocentric grid per side (51 m)
  float min_height = 0.1f;  ///< meters above the feet: lower points are floor
  float max_height = 1.5f;  ///< meters above the feet: higher points are ignored (ceiling)
  float max_depth = 6.0f;   ///< meters: farther samples are ignored
  int sample_width = 160, sample_height = 120;
  float camera_height = kProtocol.camera_height_m;  ///< meters above the feet
  sim::CameraSpec camera;   ///< HFOV of the depth image (its size is the image's)
};

class MetricMap {
 public:
  explicit MetricMap(MetricMapConfig config = {});
  /// Forgets the episode (the next add() re-centres the grid).
  void reset();
  /// The same, and the depth camera is the episode's (its field of view and
  /// height above the feet: geometry, whatever the model was trained with).
  void reset(const Protocol& protocol);
  /// Adds `depth` (CV_32FC1 meters, 0 = nothing) seen from `pose`. Throws
  /// navbench::Error for a non-float image or a non-finite pose.
  void add(const cv::Mat& depth, const sim::Pose& pose);
  /// The size x size egocentric map at `pose` into `out` (row-major, row 0
  /// ahead of the agent, the agent at the centre facing up, kUnknown where
  /// nothing was seen).
  void egocentric(const sim::Pose& pose, uint8_t* out) const;
  /// The allocentric cell state at world point (x, z) (kUnknown outside).
  uint8_t at(float x, float z) const;
  const MetricMapConfig& config() const { return config_; }

 private:
  bool cellOf(float x, float z, int& row, int& col) const;

  MetricMapConfig config_;
  std::vector<uint8_t> grid_;
  bool centred_ = false;
  float origin_x_ = 0.0f, origin_z_ = 0.0f;  // world point of the grid's centre
};

}  // namespace navbench::bc
