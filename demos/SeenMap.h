#pragma once
// Which navigable cells of one island the camera has seen: a cell is seen
// when it lies inside the horizontal field of view, within `max_range`, and
// in front of the depth the camera measured in its image column (at the
// horizon row, where the floor-to-ceiling obstacles of a home show).
#include "nav/NavigableSpace.h"
#include "sim/Pose.h"
#include "sim/Renderer.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace navbench::demos {

class SeenMap {
 public:
  /// Cells within `near` meters of the camera count as seen too (the agent
  /// stands among them).
  SeenMap(const nav::NavigableSpace& space, int island, float max_range = 6.0f, float near = 0.0f);

  /// Marks what a camera at `pose` (camera_height above the feet) seeing
  /// `depth` (CV_32FC1, meters along the optical axis) sees.
  void observe(const sim::Pose& pose, const cv::Mat& depth, const sim::CameraSpec& camera);
  bool seen(int32_t cell) const { return seen_[static_cast<size_t>(cell)] != 0; }
  /// Seen cells of the island over all of its cells, in [0, 1].
  double coverage() const;
  /// Seen cells with an unseen island cell among their 8 neighbours.
  std::vector<int32_t> frontier() const;
  const nav::NavigableSpace& space() const { return *space_; }
  int island() const { return island_; }

 private:
  const nav::NavigableSpace* space_;
  int island_;
  float max_range_;
  float near_;
  std::vector<uint8_t> seen_;  // per grid cell (row * cols + col)
  size_t seen_count_ = 0;
};

}  // namespace navbench::demos
