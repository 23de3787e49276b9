#pragma once
// Internal to scenes/ (the home generator): the clearance grid furniture
// placement consults. It answers "does a 0.5 m wide corridor still join every
// doorway of this room?" before a piece is accepted.
#include "scenes/HomeGenerator.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace navbench::scenes {

/// Free cells of one room on a 5 cm grid; walls form the border except at
/// doorways.
class RoomGrid {
 public:
  /// Grid over footprint `f`, with `door_gaps` (meters) opened through the border.
  RoomGrid(const FloorRect& f, const std::vector<FloorRect>& door_gaps);

  /// Marks `r` (meters) as blocked (0) or free (255) in `img`; the border
  /// ring is left alone unless `allow_border`.
  void mark(cv::Mat& img, const FloorRect& r, uint8_t value, bool allow_border = false) const;
  /// Blocks `r` (meters) for good.
  void block(const FloorRect& r);
  /// Clearance (m) of each cell of `occ` to the nearest blocked cell.
  cv::Mat clearance(const cv::Mat& occ) const;
  /// The cell holding floor point `p` (x, z), clamped inside the border.
  cv::Point cell(const Eigen::Vector2f& p) const;
  /// The floor point (x, z) at the centre of cell `c`.
  Eigen::Vector2f center(const cv::Point& c) const;

  /// With `extra` blocked too: the cells reachable at corridor clearance
  /// (0.25 m) from the first anchor, or empty when some anchor is cut off.
  /// `clear_out`, when given, receives the clearance image.
  std::vector<cv::Point> reachable(const FloorRect* extra, const std::vector<Eigen::Vector2f>& anchors,
                                   cv::Mat* clear_out = nullptr) const;
  /// Cells inside the room (border excluded).
  int cells() const { return nx_ * nz_; }

 private:
  FloorRect f_;
  int nx_ = 0, nz_ = 0;
  cv::Mat base_;
};

}  // namespace navbench::scenes
