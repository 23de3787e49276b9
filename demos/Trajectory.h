#pragma once
// Demonstration files: one JSON file per trajectory and a manifest.json per
// set, written under a temporary name and renamed, so a file that exists is
// complete. Frames are not stored: the simulator re-renders them from the
// poses at any resolution.
#include "demos/ClickExpert.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace navbench::demos {

/// What walked a trajectory: the click expert exploring (no goal), or the
/// shortest-path follower walking an image-goal episode (ShortestPathDemos.h;
/// one action per decision, STOP last, no click).
enum class TrajectoryKind { Exploration, ShortestPath };
/// "exploration", "shortest_path".
const char* trajectoryKindName(TrajectoryKind kind);

/// The image-goal episode a shortest-path trajectory walks.
struct TrajectoryGoal {
  std::string episode_id;
  std::string split;  ///< "straight_easy" ... "curved_hard"
  sim::Pose pose;     ///< where the goal image is rendered
  double length_shortest = 0.0;
};

struct Trajectory {
  TrajectoryKind kind = TrajectoryKind::Exploration;
  std::optional<TrajectoryGoal> goal;  ///< set for shortest-path trajectories
  std::string scene_id;    ///< scene file name, e.g. "train_003.glb"
  std::string scene_hash;  ///< FNV-1a 64 of the scene file's bytes (16 hex digits)
  uint64_t seed = 0;       ///< the expert's seed
  double coverage = 0.0;   ///< seen fraction of the start island at the end
  std::vector<Decision> decisions;
};

/// Writes `t` to `path` (temporary name, then rename). Throws navbench::Error
/// naming the file when it cannot be written.
void writeTrajectory(const std::string& path, const Trajectory& t);
/// Reads a trajectory file; throws navbench::Error naming the file and the
/// field when it is missing, truncated or malformed.
Trajectory readTrajectory(const std::string& path);


}  // namespace navbench::demos
