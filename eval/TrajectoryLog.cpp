#include "eval/TrajectoryLog.h"

#include "eval/TrajectoryPicture.h"

#include <filesystem>

namespace navbench::eval {

std::string trajectoryDataPath(const std::string& dir, const episodes::Episode& episode) {
  return std::filesystem::path(trajectoryPicturePath(dir, episode)).replace_extension(".json").string();
}

}  // namespace navbench::eval
