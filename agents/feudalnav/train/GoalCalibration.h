#pragma once
// FeudalNav's goal thresholds (GoalConfig), calibrated on episodes the
// generator makes in train homes, never on the test homes: a shortest-path
// follower walks each episode while the current frame is matched against
// its goal image (and, as negatives, against another episode's goal), and
// agents/feudalnav/GoalThresholds.h chooses the thresholds from those frames.
#include "agents/feudalnav/FeudalNavConfig.h"
#include "agents/feudalnav/GoalThresholds.h"

#include <cstdint>
#include <string>
#include <vector>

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
  GoalConfig match;     ///< the matcher and match size to calibrate (its thresholds are not read)
};

/// Frames of shortest-path walks of episodes generated in train homes, each
/// matched against its goal and another episode's (GoalThresholds.h).
struct GoalSampleRequest {
  std::string scenes;   ///< train homes (a test home is refused by its mesh hash)
  std::string hlm_dir;  ///< its SMoG encoder gives each frame's latent distance
  int episodes = 60;    ///< over the first `homes` homes, spread over the six splits
  int homes = 10;
  uint64_t generator_seed = 101;
  int threads = 0;
  GoalConfig match;     ///< the matcher and match size the frames are described with
  std::string who = "goal calibration";  ///< names the caller in messages
  bool other_home_negatives = false;     ///< also match each frame against a goal of another home
  /// Not empty: instead of generated episodes' shortest paths, the poses of
  /// the trajectories `eval --trajectories` wrote under this directory (of
  /// train-home episodes: a trajectory of another home is refused), every
  /// `every`-th one (the agent's goal_every).
  std::string trajectories;
  int every = 2;
  /// Also estimate the goal camera's distance on every frame that matches
  /// its goal (GoalSample::pose_distance, goalPoseDistance).
  bool goal_pose = false;
};

struct GoalSampleSet {
  std::vector<GoalSample> samples;
  size_t episodes = 0, homes = 0;
  double check_ms = 0.0;  ///< mean ms per frame to describe it and match it against its goal
};

/// Throws navbench::Error for missing homes or too few episodes.
GoalSampleSet collectGoalSamples(const GoalSampleRequest& request);

struct GoalCalibration {
  GoalConfig config;
  std::string json;  ///< what was written
};

/// Throws navbench::Error for missing homes or a malformed existing file.
GoalCalibration calibrateGoal(const GoalCalibrationRequest& request);

}  // namespace navbench::feudalnav
