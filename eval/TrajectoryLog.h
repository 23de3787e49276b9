#pragma once
// Where `eval --trajectories` puts the machine-readable twin of a
// trajectory picture: DIR/<path_type>_<difficulty>/<episode_id>.json, in the
// format of episodes/TrajectoryRecord.h.
#include "episodes/Episode.h"

#include <string>

namespace navbench::eval {

/// The picture's path (trajectoryPicturePath) with ".json" for ".png".
std::string trajectoryDataPath(const std::string& dir, const episodes::Episode& episode);

}  // namespace navbench::eval
