#pragma once
// The DD-PPO baseline of Table 1 (torch-free header): an RL policy trained
// with PPO in navbench's train homes (`navbench train ddppo`), Habitat's
// ImageNav setup at CPU scale.
//
// The policy: one small CNN, shared by the observation and the goal, encodes
// each RGB-D frame (a square centre crop of the protocol camera, at the
// preset's size) to a vector; [frame, goal, previous-action embedding] ->
// Linear + ReLU -> a GRU -> an actor over the 4 actions and a critic.
// Habitat's uses a ResNet-50 per image and a 2-layer LSTM 512; see the
// manifest's deviations_from_paper.
//
// A model directory:
//   policy.pt      the policy's weights (the newest checkpoint's)
//   model.json     the manifest, rewritten at every checkpoint (steps so far)
//   curve.csv      validation success and SPL against steps
//   checkpoints/   step_NNNNNNNNNN/{checkpoint.pt, state.json}: weights,
//                  optimizer and RNG states for --resume (newest kept)
#include "agents/AgentRegistry.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace navbench::ddppo {

/// The actor's outputs, in order; the previous-action token is 1 + action,
/// kStartToken before the first step.
enum DdppoAction : int { kStop = 0, kForward = 1, kLeft = 2, kRight = 3 };
inline constexpr int kActions = 4;
inline constexpr int kStartToken = 0;
inline constexpr int kActionTokens = 5;

/// The network's shape (what model.json records and the agent rebuilds).
struct PolicyShape {
  int size = 64;          ///< frames are size x size pixels
  int cnn_channels = 32;  ///< the CNN's widest layer
  int embedding = 256;    ///< per-frame vector
  int hidden = 256;       ///< GRU state
  /// Horizontal field of view (deg) of the square crop of the protocol's
  /// 640x480, HFOV 120 camera that the policy sees (the training camera's).
  double hfov_deg = 0.0;
};

struct DdppoPreset {
  std::string name;
  PolicyShape shape;
  int num_envs = 8;          ///< simulators stepped in lockstep
  int rollout = 128;         ///< steps per env per update (Habitat: 64)
  int ppo_epochs = 2;        ///< Habitat: 2
  int minibatches = 2;       ///< Habitat: 2
  double lr = 2.5e-4;        ///< Adam (Habitat: 2.5e-4, eps 1e-5)
  double clip = 0.2;         ///< Habitat: 0.2
  double gamma = 0.99, lambda = 0.95;  ///< GAE (Habitat: 0.99, 0.95)
  double value_coef = 0.5;   ///< Habitat: 0.5
  double entropy_coef = 0.01;  ///< Habitat: 0.01
  double max_grad_norm = 0.2;  ///< Habitat: 0.2
  int max_steps = 500;       ///< episode cap in training (Habitat's ImageNav: 1000; the protocol: 500)
  double slack = 1e-4, success_reward = 2.5;  ///< Habitat's ImageNav reward
  long long steps = 10'000'000;    ///< total environment steps (--steps)
  long long eval_every = 500'000;  ///< steps between curve points
  long long checkpoint_every = 250'000;  ///< steps between checkpoints
  /// Episodes an env runs in one home before it draws another: a new home
  /// rebuilds its simulator (bench ddppo: 8 cost a third of the stepping).
  int episodes_per_scene = 32;
};

/// "quick" (tests), "cpu" (the 10M-step run on 2 cores) or "paper"
/// (Habitat's PPO settings); navbench::Error naming the value otherwise.
DdppoPreset ddppoPreset(const std::string& name);
nlohmann::json ddppoPresetJson(const DdppoPreset& p);
nlohmann::json policyShapeJson(const PolicyShape& s);
/// The crop's HFOV (deg) for a camera of `width` x `height`, HFOV `hfov_deg`:
/// the square centre crop of side `height` (the policy's field of view).
double squareCropHfov(int width, int height, double hfov_deg);

struct DdppoOptions {
  std::string model;  ///< model.json of a trained policy
  int torch_threads = 1;
  /// Sample actions from the policy (seeded per episode: deterministic), as
  /// Habitat evaluates; false: the most likely action.
  bool sample = true;
};

/// A trained policy's manifest as the agent reads it.
struct DdppoManifest {
  PolicyShape shape;
  std::string weights_fnv1a64;  ///< policy.pt's
  long long steps_trained = 0;
};
/// Reads PATH (model.json); navbench::Error naming the file and field for a
/// missing file, malformed JSON, another kind or a bad value.
DdppoManifest readDdppoManifest(const std::string& path);

/// The registry entry `ddppo`.
agents::AgentInfo describeDdppoAgent(std::function<std::shared_ptr<const agents::AgentModel>(const DdppoOptions&)> load,
                                     std::string default_model);

/// The model of `options` (model.json and policy.pt, checked by hash). In
/// the torch plugin.
std::shared_ptr<const agents::AgentModel> loadDdppoModel(const DdppoOptions& options);

}  // namespace navbench::ddppo
