#pragma once
// An image-goal environment over an episode dataset, for Python users: the
// evaluator's protocol (eval/EpisodeProtocol.h, the same code) one step at a
// time. reset() starts the next episode (or a chosen one) with its goal
// rendered at the goal pose; step() applies one action; STOP ends the episode
// (terminated), and so does the max_steps-th action (truncated).
#include "episodes/Episode.h"
#include "eval/EpisodeProtocol.h"
#include "eval/SceneCache.h"
#include "metrics/Spl.h"
#include "nav/ShortestPathFollower.h"
#include "sim/Simulator.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace navbench::python {

struct ImageNavEnvConfig {
  int width = 640;
  int height = 480;
  int max_steps = 500;  ///< NRNS: an episode ends after 500 actions
  scenes::UpAxis up = scenes::UpAxis::Y;
};

/// How a finished episode scored (empty while it runs).
struct EpisodeOutcome {
  bool success = false;
  double spl = 0.0;
  double distance_to_goal = 0.0;
  std::string termination;
};

class ImageNavEnv {
 public:
  /// Reads every split file under `episodes_dir` (kAllSplits order) and
  /// resolves their scenes in `scenes_dir`; throws navbench::Error naming
  /// the file for a missing or malformed dataset, or an empty one.
  ImageNavEnv(const std::string& episodes_dir, const std::string& scenes_dir, ImageNavEnvConfig config = {});

  /// Starts episode `index` (the next one in order when none is given,
  /// wrapping around). Throws for an index out of range, or an episode whose
  /// start is not navigable or whose poses are not finite.
  const sim::Observation& reset(std::optional<size_t> index = std::nullopt);
  /// One action. Throws when no episode runs (before reset, after the end).
  const sim::Observation& step(sim::Action action);

  bool running() const { return started_ && run_.running(); }
  bool terminated() const { return started_ && run_.stopped(); }  ///< STOP was called
  bool truncated() const { return started_ && run_.truncated(); }  ///< max_steps actions without STOP
  const std::optional<EpisodeOutcome>& outcome() const { return outcome_; }
  int steps() const { return run_.steps(); }
  double pathLength() const { return run_.pathLength(); }
  int collisions() const { return run_.collisions(); }
  const sim::Observation& goal() const { return goal_; }
  const episodes::Episode& episode() const;
  size_t episodeIndex() const { return index_; }
  const std::vector<episodes::Episode>& episodes() const { return episodes_; }
  const sim::Pose& pose() const;

  // Ground truth, for analysis and baselines (never part of an observation).
  double distanceToGoal() const;         ///< 3-D Euclidean, as success measures it
  double geodesicToGoal() const;         ///< shortest walking distance
  sim::Action shortestPathAction();      ///< the evaluator's oracle follower

 private:
  ImageNavEnvConfig config_;
  std::vector<episodes::Episode> episodes_;
  std::vector<std::string> scene_paths_;
  eval::SceneCache cache_;
  std::shared_ptr<const eval::SceneResources> resources_;
  std::unique_ptr<sim::Simulator> sim_;
  std::unique_ptr<nav::ShortestPathFollower> follower_;
  sim::Observation goal_;
  eval::EpisodeProtocol run_;
  size_t index_ = 0;
  size_t next_ = 0;
  bool started_ = false;
  std::optional<EpisodeOutcome> outcome_;
};

}  // namespace navbench::python
