#pragma once
// The train homes a demonstration set is made in (or a trainer re-renders):
// loaded from a directory of .glb files and prepared for the click expert.
// A home of the built-in test set is refused whatever its file name, by the
// hash of its mesh.
#include "demos/DemoGenerator.h"
#include "demos/FrameLoader.h"

#include <map>

#include <string>
#include <vector>

namespace navbench::app {

/// The .glb homes of `dir` in name order (the first `count` when > 0),
/// loaded with collision, the body's navigable space, the expert's planning
/// space and room labels (from the sidecar .json when there is one). Throws
/// navbench::Error for a missing or empty directory and for a test home.
std::vector<demos::DemoScene> loadTrainHomes(const std::string& dir, int count);

/// The meshes a demonstration set was made in, for re-rendering its frames:
/// every scene id of `trajectories`, loaded from `dir` (no navigable space
/// is built). Throws navbench::Error naming a missing file.
std::map<std::string, demos::FrameScene> loadFrameScenes(const std::string& dir,
                                                         const std::vector<demos::Trajectory>& trajectories);

}  // namespace navbench::app
