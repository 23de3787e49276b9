#pragma once
// Per-episode top-down trajectory pictures (`navbench eval --trajectories`):
// the home's top-down map with its navigable area, the geodesic shortest path
// start -> goal, the path the agent walked, start and goal markers with their
// headings, and a caption (episode id, termination, SPL).
//
// The base map (top-down render + navigable overlay) is the expensive part, so
// TrajectoryMapCache renders it once per scene and every picture copies it.
#include "eval/SceneCache.h"
#include "episodes/Episode.h"
#include "metrics/EpisodeResult.h"
#include "scenes/TopDown.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace navbench::eval {

/// Colours (RGB) of the picture's elements.
inline const cv::Scalar kTrajectoryShortestColor{40, 110, 235};  ///< geodesic shortest path
inline const cv::Scalar kTrajectoryWalkedColor{225, 40, 30};     ///< path the agent walked
inline const cv::Scalar kTrajectoryStartColor{255, 200, 0};      ///< start marker and heading
inline const cv::Scalar kTrajectoryGoalColor{190, 0, 190};       ///< goal marker and heading
inline constexpr int kTrajectoryMarkerRadiusPx = 6;              ///< start/goal dot radius, pixels

/// Top-down settings of trajectory base maps (the scenes topdown defaults).
scenes::TopDownOptions trajectoryMapOptions();

/// Renders `res`'s scene top-down (trajectoryMapOptions()) with its navigable
/// area drawn over it.
scenes::TopDownMap renderTrajectoryBaseMap(const SceneResources& res);

/// Base maps by scene path, each rendered once on first use. Thread-safe:
/// workers asking for a scene being rendered wait for that render.
class TrajectoryMapCache {
 public:
  /// The base map of `res`'s scene; throws what the render throws (to every waiter).
  std::shared_ptr<const scenes::TopDownMap> get(const SceneResources& res);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_future<std::shared_ptr<const scenes::TopDownMap>>> entries_;
};

/// Draws one episode's picture on a copy of `base`. `walked` are the agent's
/// feet positions from the start on (meters); `shortest` the geodesic path
/// start -> goal (may be empty when unreachable).
cv::Mat drawTrajectoryPicture(const scenes::TopDownMap& base, const episodes::Episode& episode,
                              const std::vector<Eigen::Vector3f>& walked,
                              const std::vector<Eigen::Vector3f>& shortest,
                              const metrics::EpisodeResult& result);

/// DIR/<path_type>_<difficulty>/<episode_id>.png (characters of the id other
/// than letters, digits, '.', '-', '_' become '_').
std::string trajectoryPicturePath(const std::string& dir, const episodes::Episode& episode);

}  // namespace navbench::eval
