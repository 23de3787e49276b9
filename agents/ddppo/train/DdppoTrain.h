#pragma once
// `navbench train ddppo`: PPO over B simulators stepped in lockstep
// (eval::VectorEnv) on image-goal episodes made in train homes.
//
// The run is cut into segments of checkpoint_every steps (rounded to whole
// updates of num_envs x rollout steps). Every segment starts every env on a
// fresh episode drawn from a stream seeded by (seed, segment), with a zero
// GRU state, and ends with a checkpoint (weights, optimizer, torch's RNG,
// counters): so a run resumed from any checkpoint is bit-identical to one
// that never stopped. Each checkpoint also rewrites policy.pt and model.json,
// so the directory is an evaluable model at every moment; every eval_every
// steps the policy runs the validation episodes under the evaluator's
// protocol and a row goes into curve.csv.
//
// Determinism promised: for a fixed --torch-threads, the same seed and data
// give the same weights for any --threads (env workers). Different torch
// thread counts may round differently.
#include "agents/ddppo/DdppoConfig.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace navbench::ddppo {

struct DdppoTrainRequest {
  std::string episodes_dir;  ///< a dataset made in train homes (navbench episodes generate)
  std::string scenes;        ///< its homes
  std::string val_episodes;  ///< validation episodes in train homes ("": no curve)
  int val_limit = 0;         ///< validation episodes used per split (0 = all)
  std::string out;
  DdppoPreset preset;
  uint64_t seed = 0;
  bool resume = false;
  int threads = 1;        ///< env worker threads (K)
  int torch_threads = 0;  ///< 0 = one per core
  /// false: no checkpoints, policy or curve are written and nothing is
  /// evaluated (`bench ddppo`); the run stops at preset.steps.
  bool write = true;
  nlohmann::json provenance = nlohmann::json::object();
  /// Called after each checkpoint with the steps done (tests interrupt here).
  std::function<void(long long steps)> after_checkpoint;
};

/// Where a run's time went (seconds, this session).
struct DdppoTiming {
  double simulation = 0.0;  ///< stepping the envs and packing their frames
  double inference = 0.0;   ///< the policy's forward passes while collecting
  double update = 0.0;      ///< PPO's epochs (forward, backward, optimizer), of which:
  double update_encode = 0.0;     ///<   the CNN's forward over the minibatches' frames and goals
  double update_recurrent = 0.0;  ///<   the GRU unrolled over the rollout, the heads and the loss
  double update_backward = 0.0;   ///<   backward (CNN and GRU), gradient clipping, Adam
  double evaluation = 0.0;  ///< validation runs
  double scene_load = 0.0;  ///< loading homes (counted in simulation too)
  double total = 0.0;
};

struct DdppoTrainResult {
  long long steps = 0;             ///< environment steps in total (all sessions)
  long long steps_this_session = 0;
  DdppoTiming timing;
  double mean_return = 0.0, success = 0.0;  ///< over the last 100 training episodes
  long long episodes = 0;                   ///< training episodes finished (all sessions)
  std::string model_json;                   ///< "" when request.write is false
};

/// Trains (or continues) a policy into request.out. Throws navbench::Error
/// for bad data (a test home, an empty dataset), a run already there without
/// --resume, or a checkpoint whose settings differ.
DdppoTrainResult trainDdppo(const DdppoTrainRequest& request);

}  // namespace navbench::ddppo
