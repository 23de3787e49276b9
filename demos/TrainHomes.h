#pragma once
// The train homes a demonstration set is made in, a trainer re-renders or a
// calibration walks: loaded from a directory of .glb files. Every path that
// loads homes for training or calibration comes through here, and a home of
// the built-in test set is refused whatever its file name, by the hash of
// its mesh: the test homes are for evaluation only.
#include "demos/DemoGenerator.h"
#include "demos/FrameLoader.h"

#include <map>

#include <string>
#include <vector>

namespace navbench::demos {

/// Throws navbench::Error naming `file` when its FNV-1a 64 hash (16 hex
/// digits, as fileFnv1aHex gives) is a built-in test home's; `use` says what
/// the home was meant for.
void refuseTestHome(const std::string& file, const std::string& hash, const std::string& use);

/// The .glb files of `dir` in name order (the first `count` when > 0), every
/// one checked by refuseTestHome. Throws navbench::Error for a missing or
/// empty directory and for a test home.
std::vector<std::string> trainHomeFiles(const std::string& dir, int count, const std::string& use);

/// The .glb homes of `dir` in name order (the first `count` when > 0),
/// loaded with collision, the body's navigable space, the expert's planning
/// space and room labels (from the sidecar .json when there is one). Throws
/// navbench::Error for a missing or empty directory and for a test home.
std::vector<DemoScene> loadTrainHomes(const std::string& dir, int count);

/// The meshes a demonstration set was made in, for re-rendering its frames:
/// every scene id of `trajectories`, loaded from `dir` (no navigable space
/// is built). Throws navbench::Error naming a missing file or a test home.
std::map<std::string, FrameScene> loadFrameScenes(const std::string& dir, const std::vector<Trajectory>& trajectories);

/// The frames a trainer reads: `trajectories` over their homes loaded from
/// `dir` (loadFrameScenes' checks, a test home refused).
DemoFrames trainingFrames(std::vector<Trajectory> trajectories, const std::string& dir);

}  // namespace navbench::demos
