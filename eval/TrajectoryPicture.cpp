#include "eval/TrajectoryPicture.h"

#include "eval/MapOverlay.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>

namespace navbench::eval {

scenes::TopDownOptions trajectoryMapOptions() { return {}; }

scenes::TopDownMap renderTrajectoryBaseMap(const SceneResources& res) {
  scenes::TopDownMap map = scenes::renderTopDown(*res.scene, trajectoryMapOptions());
  overlayNavigable(map, *res.space);
  return map;
}

std::shared_ptr<const scenes::TopDownMap> TrajectoryMapCache::get(const SceneResources& res) {
  std::promise<std::shared_ptr<const scenes::TopDownMap>> promise;
  std::shared_future<std::shared_ptr<const scenes::TopDownMap>> future;
  bool mine = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(res.path);
    if (it != entries_.end()) {
      future = it->second;
    } else {
      future = promise.get_future().share();
      entries_.emplace(res.path, future);
      mine = true;
    }
  }
  // The first asker renders outside the lock, so other scenes are not held up.
  if (mine) {
    try {
      promise.set_value(std::make_shared<const scenes::TopDownMap>(renderTrajectoryBaseMap(res)));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
  }
  return future.get();
}

cv::Mat drawTrajectoryPicture(const scenes::TopDownMap& base, const episodes::Episode& episode,
                              const std::vector<Eigen::Vector3f>& walked,
                              const std::vector<Eigen::Vector3f>& shortest,
                              const metrics::EpisodeResult& result) {
  scenes::TopDownMap map = base;
  map.rgb = base.rgb.clone();
  // Caption first, so nothing of the episode is ever hidden under it.
  const std::string caption = fmt::format("{}: {}, SPL {:.2f}", episode.episode_id,
                                          metrics::terminationName(result.termination), result.spl);
  int baseline = 0;
  double scale = 0.45;
  cv::Size text = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  if (text.width + 8 > map.rgb.cols) {  // shrink to fit narrow homes
    scale *= static_cast<double>(std::max(1, map.rgb.cols - 8)) / text.width;
    text = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  }
  cv::rectangle(map.rgb, cv::Rect(0, 0, text.width + 8, text.height + baseline + 6), cv::Scalar(255, 255, 255),
                cv::FILLED);
  cv::putText(map.rgb, caption, cv::Point(4, text.height + 3), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(20, 20, 20), 1, cv::LINE_AA);

  // The shortest path wider and underneath, so a walk along it leaves both visible.
  if (shortest.size() >= 2) scenes::drawPolyline(map, shortest, kTrajectoryShortestColor, 5);
  if (walked.size() >= 2) scenes::drawPolyline(map, walked, kTrajectoryWalkedColor, 2);
  const sim::Pose start = episode.start.toPose();
  const sim::Pose goal = episode.goal.toPose();
  scenes::drawHeading(map, start.position, start.yaw, kTrajectoryStartColor);
  scenes::drawHeading(map, goal.position, goal.yaw, kTrajectoryGoalColor);
  scenes::drawPoint(map, start.position, kTrajectoryStartColor, kTrajectoryMarkerRadiusPx);
  scenes::drawPoint(map, goal.position, kTrajectoryGoalColor, kTrajectoryMarkerRadiusPx);
  return map.rgb;
}

std::string trajectoryPicturePath(const std::string& dir, const episodes::Episode& episode) {
  std::string id = episode.episode_id;
  for (char& c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '-' || c == '_';
    if (!ok) c = '_';
  }
  if (id.empty() || id == "." || id == "..") id = "_" + id;
  const std::string split =
      fmt::format("{}_{}", pathTypeName(episode.path_type), difficultyName(episode.difficulty));
  return (std::filesystem::path(dir) / split / (id + ".png")).string();
}

}  // namespace navbench::eval
