#pragma once
// FeudalNav's goal thresholds (GoalConfig), calibrated on episodes the
// generator makes in train homes, never on the test homes: a shortest-path
// follower walks each episode while the current frame is matched against
// its goal image (and, as negatives, against another episode's goal), and
// agents/feudalnav/GoalThresholds.h chooses the thresholds from those frames.
#include "agents/feudalnav/FeudalNavConfig.h"

#include <cstdint>
#include <string>

namespace navbench::feudalnav {

struct GoalCalibrationRequest {
  std::string scenes;   ///< train homes (.glb; a test home is refused by its mesh hash)
  std::string hlm_dir;  ///< its SMoG encoder gives the latent gate
  std::string out;      ///< goal_calibration.json (samples' summary and the thresholds)
  int episodes = 60;    ///< generated over the first homes, spread over the six splits
  int homes = 10;
  uint64_t seed = 0;
  int threads = 0;
  bool resume = false;  ///< an existing `out` is read back
};

struct GoalCalibration {
  GoalConfig config;
  std::string json;  ///< what was written
};

/// Throws navbench::Error for missing homes or a malformed existing file.
GoalCalibration calibrateGoal(const GoalCalibrationRequest& request);

}  // namespace navbench::feudalnav
