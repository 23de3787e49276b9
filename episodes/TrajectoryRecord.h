#pragma once
// The machine-readable record of one episode run (`eval --trajectories`
// writes it beside the picture): the episode's pose, action and collision at
// every step. The one place that knows the format: the evaluator writes it,
// analyses (the recognition bench's recorded walks) read it back.
#include "episodes/Episode.h"
#include "sim/Observation.h"
#include "sim/Pose.h"

#include <string>
#include <vector>

namespace navbench::episodes {

/// One step of an episode: the action taken (none at step 0, the start) and
/// the pose and collision after it.
struct TrajectoryStep {
  sim::Pose pose;
  bool has_action = false;
  sim::Action action = sim::Action::Stop;
  bool collided = false;
};

/// The JSON document: {"episode_id", "scene_id", "path_type", "difficulty",
/// "agent", "goal": {"position", "yaw_deg"}, "steps": [{"step", "position",
/// "yaw_deg", "action" (null at the start), "collided"}]}.
std::string trajectoryJson(const Episode& episode, const std::string& agent, const std::vector<TrajectoryStep>& steps);

/// What an analysis reads back of a trajectoryJson document.
struct RecordedTrajectory {
  std::string scene_id;
  sim::Pose goal;
  std::vector<sim::Pose> poses;  ///< every step's, the start first; never empty
};

/// Reads `path`; throws navbench::Error naming the file and the field for a
/// missing, malformed or empty record.
RecordedTrajectory readTrajectoryJson(const std::string& path);

}  // namespace navbench::episodes
