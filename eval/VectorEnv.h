#pragma once
// B image-goal environments stepped in lockstep on K threads, for
// reinforcement learning (`train ddppo`) and Python's VectorImageNavEnv: each
// env runs episodes under the evaluator's protocol (EpisodeProtocol, the same
// code), drawn at random from a dataset, and is reset as soon as one ends
// (gymnasium's vector autoreset: the step that ends an episode already
// returns the next episode's first observation; info() describes the step
// that ended the old one).
//
// Reward (Habitat's ImageNav): -(d_t - d_{t-1}) - slack each step, d the
// geodesic from the agent's feet to the goal position, plus `success` when a
// STOP ends the episode within the success radius. An unreachable d (+inf,
// off the map) counts as no progress.
//
// Threads: env i belongs to worker i % K for its whole life (its simulator's
// EGL context is current there); results do not depend on K. Episodes come
// from env i's own seeded stream, so the same seed gives the same episodes
// for any K. A scene change rebuilds the env's simulator, so each env runs
// `episodes_per_scene` episodes in one home before it draws another.
#include "eval/Evaluator.h"
#include "eval/SceneCache.h"
#include "sim/Simulator.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace navbench::eval {

/// Habitat's ImageNav reward terms.
struct RewardConfig {
  double slack = 1e-4;   ///< subtracted every step
  double success = 2.5;  ///< added when STOP ends the episode within the success radius
};

struct VectorEnvConfig {
  int num_envs = 4;     ///< B
  int threads = 1;      ///< K worker threads (1 <= K <= B)
  int max_steps = kMaxEpisodeSteps;  ///< an episode ends (truncated) after this many actions
  /// Camera, motion and noise of every env; the protocol's 640x480 by default.
  sim::SimulatorConfig sim;
  RewardConfig reward;
  uint64_t seed = 0;           ///< episode draws (and actuation noise) of every env
  int episodes_per_scene = 8;  ///< episodes an env runs in one home before it draws another
  scenes::UpAxis up = scenes::UpAxis::Y;
};

/// What the last step() did in one env.
struct EnvStepInfo {
  double reward = 0.0;
  bool terminated = false;  ///< STOP ended the episode
  bool truncated = false;   ///< max_steps actions ended it
  bool done() const { return terminated || truncated; }
  // Of the episode this step ended (valid when done()):
  bool success = false;
  double spl = 0.0;
  double distance_to_goal = 0.0;  ///< meters, as success measures it
  int steps = 0;                  ///< actions taken
  double episode_return = 0.0;    ///< summed reward
  size_t episode_index = 0;       ///< into the dataset
};

class VectorEnv {
 public:
  /// Throws navbench::Error for a bad config (named field and value) or no
  /// episodes. Scenes load lazily, through `cache` (null: a fresh one).
  VectorEnv(std::vector<EvalEpisode> episodes, VectorEnvConfig config, std::shared_ptr<SceneCache> cache = nullptr);
  ~VectorEnv();
  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  int size() const { return config_.num_envs; }
  const VectorEnvConfig& config() const { return config_; }

  /// Starts an episode in every env (also called by the constructor's first
  /// step() when not called before). Throws navbench::Error when a scene
  /// cannot be loaded or no episode of the dataset can start.
  void reset();
  /// One action per env (actions.size() == size()), all envs in parallel;
  /// ended episodes are replaced by the next (see above).
  void step(const std::vector<sim::Action>& actions);

  /// Env i's current observation (its buffers are reused by the next step).
  const sim::Observation& observation(int i) const;
  /// The goal observation of env i's current episode.
  const sim::Observation& goal(int i) const;
  /// What the last step() did in env i (all zero after reset()).
  const EnvStepInfo& info(int i) const;
  /// Env i's current episode, its index into the dataset, its actions so far.
  const episodes::Episode& episode(int i) const;
  size_t episodeIndex(int i) const;
  int episodeSteps(int i) const;
  /// Env i's geodesic to the goal now (meters; +inf when unreachable).
  double geodesicToGoal(int i) const;
  /// Episodes started in env i so far (a counter that salts its seeds).
  uint64_t episodesStarted(int i) const;
  /// Episodes skipped because they could not start (startProblem()).
  size_t skippedEpisodes() const;

 private:
  struct Slot;
  class Pool;
  void startNext(Slot& slot);
  void stepSlot(Slot& slot, sim::Action action);
  /// fn(slot) for every env, each on its own worker thread.
  void forEachSlot(const std::function<void(Slot&)>& fn);

  VectorEnvConfig config_;
  std::vector<EvalEpisode> episodes_;
  std::vector<std::vector<size_t>> by_scene_;  // episode indices of each distinct scene
  std::vector<size_t> scene_of_;               // episode index -> by_scene_ index
  std::shared_ptr<SceneCache> cache_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::unique_ptr<Pool> pool_;
  bool started_ = false;
};

}  // namespace navbench::eval
