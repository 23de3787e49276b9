#pragma once
// FeudalNav's deterministic low-level worker ("Det"): turns a click in the
// current image into at most two actions, as LAVN turned every human click
// into actions. With the click (u, v) in a W x H image:
//  - if |u - W/2| > W/10, turn 15 degrees towards it: TURN_LEFT when u < W/2,
//    TURN_RIGHT otherwise;
//  - then, if v <= 0.6 H and the mean depth over rows >= 0.3 H and columns
//    [0.3 W, 0.6 W) is above 0.4 m (room ahead), MOVE_FORWARD.
// The click expert (demonstrations) and FeudalNav's "Det" rows use it.
#include "sim/Observation.h"

#include <opencv2/core.hpp>

#include <array>

namespace navbench::agents {

/// A click in image pixels: u to the right, v down, (0, 0) the top-left corner.
struct Click {
  double u = 0.0;
  double v = 0.0;
};

/// The rule's constants, as fractions of the image size and meters.
struct DetWorkerConfig {
  double turn_band = 0.1;        ///< no turn while |u - W/2| <= turn_band * W
  double forward_max_v = 0.6;    ///< forward only for clicks at v <= forward_max_v * H (not the floor)
  double window_top = 0.3;       ///< depth window: rows from window_top * H to the bottom ...
  double window_left = 0.3;      ///< ... columns from window_left * W ...
  double window_right = 0.6;     ///< ... up to (excluding) window_right * W
  double min_clearance = 0.4;    ///< meters: forward only when the window's mean depth is above this
};

/// The 0-2 actions of one click, in the order they are taken.
struct DetActions {
  std::array<sim::Action, 2> actions{sim::Action::Stop, sim::Action::Stop};
  int count = 0;
  sim::Action operator[](int i) const { return actions[static_cast<size_t>(i)]; }
};

/// Applies the rule to a click on `depth` (CV_32FC1, meters, the image the
/// click was made on; its size gives W and H). Throws navbench::Error for an
/// empty or non-float depth image or a click that is not finite.
DetActions detWorkerActions(const Click& click, const cv::Mat& depth, const DetWorkerConfig& config = {});

/// Mean depth (meters) of the rule's window of `depth` (see DetWorkerConfig).
double detWindowDepth(const cv::Mat& depth, const DetWorkerConfig& config = {});

}  // namespace navbench::agents
