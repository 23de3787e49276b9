#pragma once
// The machine-readable twin of a trajectory picture (`eval --trajectories`):
// DIR/<path_type>_<difficulty>/<episode_id>.json holds the episode's pose,
// action and collision at every step, for analyses a picture cannot feed.
#include "episodes/Episode.h"
#include "sim/Observation.h"
#include "sim/Pose.h"

#include <string>
#include <vector>

namespace navbench::eval {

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
std::string trajectoryJson(const episodes::Episode& episode, const std::string& agent,
                           const std::vector<TrajectoryStep>& steps);

/// The picture's path (trajectoryPicturePath) with ".json" for ".png".
std::string trajectoryDataPath(const std::string& dir, const episodes::Episode& episode);

}  // namespace navbench::eval
