#pragma once
// One episode under NRNS's protocol, one action at a time, as the evaluator
// and ImageNavEnv (python/) both run it: the goal is rendered at the goal
// pose and the simulator reset to the start; every action then counts as a
// step, STOP ends the episode, any other action moves the agent (its path
// length and collisions add up) and the max_steps-th action ends it. The end
// is scored by metrics::scoreEpisode at the simulator's pose.
#include "episodes/Episode.h"
#include "metrics/Spl.h"
#include "nav/NavigableSpace.h"
#include "sim/Simulator.h"

#include <string>

namespace navbench::eval {

/// "" when `episode` can start in `space` (finite start and goal poses, the
/// start within 0.1 m of the navigable floor), else why not; `scene` names
/// the scene file in that message.
std::string startProblem(const episodes::Episode& episode, const nav::NavigableSpace& space, const std::string& scene);

class EpisodeProtocol {
 public:
  /// Starts `episode` (startProblem() found nothing) on `sim`, which must
  /// outlive the episode. Returns the goal's observation, rendered before the
  /// reset; the start's is observation().
  sim::Observation start(sim::Simulator& sim, const episodes::Episode& episode, int max_steps);
  /// One action, counted; true when it ended the episode. `agent_error`
  /// (optional): the agent failed to give one, which ends the episode as an
  /// agent error with that message.
  bool step(sim::Action action, const std::string* agent_error = nullptr);
  /// Ends the episode before its first step as an agent error.
  void failAtStart(std::string message);
  /// The score of the ended (or abandoned) episode at the simulator's pose;
  /// end() then holds what it was computed from.
  metrics::EpisodeScore score();

  bool running() const { return sim_ && !over_; }
  bool stopped() const { return end_.stop_called; }  ///< STOP ended it
  bool truncated() const { return truncated_; }      ///< max_steps actions without STOP
  const sim::Observation& observation() const { return *obs_; }
  int steps() const { return steps_; }
  int collisions() const { return collisions_; }
  double pathLength() const { return path_; }
  const metrics::EpisodeEnd& end() const { return end_; }
  /// Meters from the agent's feet to the goal as success measures it (the
  /// same function, the goal in the file's double precision).
  double distanceToGoal() const;
  /// Failure accounting over every pose so far, the start included
  /// (metrics::EpisodeResult's fields of the same names).
  double minDistanceToGoal() const { return min_distance_; }
  int firstStepWithinSuccess() const { return first_within_; }
  bool goalInViewWithinSuccess() const { return goal_in_view_; }

 private:
  /// Updates the failure accounting at the current pose.
  void observePose();

  sim::Simulator* sim_ = nullptr;
  const sim::Observation* obs_ = nullptr;
  metrics::EpisodeEnd end_;
  int max_steps_ = 0, steps_ = 0, collisions_ = 0;
  double path_ = 0.0;
  bool over_ = false, truncated_ = false;
  float goal_yaw_ = 0.0f;  // the goal pose's heading (radians)
  double min_distance_ = 0.0;
  int first_within_ = -1;
  bool goal_in_view_ = false;
};

}  // namespace navbench::eval
