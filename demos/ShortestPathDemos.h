#pragma once
// Shortest-path demonstrations: the training data of behaviour-cloning
// agents (NRNS's passive videos). Image-goal episodes are made in the train
// homes by the test set's generator and rules (episodes/EpisodeGenerator.h),
// and each one is walked from its start by the shortest-path follower with
// the generator's goal radius, so the walk ends on the goal pose. Each
// trajectory file (kind shortest_path) records the episode's goal and, per
// step, the pose and the follower's one action, STOP last. Frames are
// re-rendered from the poses (FrameLoader.h), as for exploration sets.
#include "demos/DemoGenerator.h"
#include "episodes/EpisodeGenerator.h"

#include <string>
#include <vector>

namespace navbench::demos {

struct ShortestPathPreset {
  std::string name;
  episodes::SplitQuotas quotas{};  ///< episodes per split
  int scenes = 0;                  ///< homes used (the first N given); 0 = all
};

/// "quick": 2 per split in 3 homes (tests); "cpu": 500 per split (3,000
/// episodes, the BC agents' cpu preset); "paper": 834 per split (5,004
/// episodes). Throws navbench::Error naming the preset.
ShortestPathPreset shortestPathPreset(const std::string& name);

struct ShortestPathRequest {
  std::string out;  ///< directory, created
  ShortestPathPreset preset;
  uint64_t seed = 0;
  int threads = 0;  ///< 0 = one per core
};

/// Generates the set into request.out (manifest.json last). The files are
/// the same for any thread count. Throws navbench::Error for no scene or an
/// unwritable directory.
DemoSummary generateShortestPathDemos(const std::vector<DemoScene>& scenes, const ShortestPathRequest& request);

/// Walks `episode` from its start with the follower in `sim` (motion only is
/// enough): one decision per action, STOP last. The goal is the episode's.
Trajectory walkEpisode(sim::Simulator& sim, const nav::Geodesic& geodesic, const episodes::Episode& episode,
                       const episodes::GeneratorConfig& config = {});

}  // namespace navbench::demos
