#pragma once
// The NRNS baseline (Hahn et al. 2021) as an agent (torch-free header): its
// training presets, its registry entries and its model directory.
//
// A model directory (`navbench train nrns`):
//   nets.pt               the distance GCN, the switch and the goal head
//   features.f32, goal_features.f32   the frozen encoder's features (a cache)
//   checkpoints/          per epoch (learn::Trainer), for --resume
//   model.json            the manifest (written last)
// Image features come from a FeudalNav model's frozen SMoG encoder trained in
// navbench's train homes (NRNS's Places365 ResNet cannot be had offline).
#include "agents/AgentRegistry.h"
#include "agents/nrns/GraphTensors.h"
#include "agents/nrns/NrnsPolicy.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>

namespace navbench::nrns {

struct NrnsPreset {
  std::string name;
  int epochs = 10;
  int batch = 32;           ///< training units a batch: graphs and view-goal pairs, mixed
  double lr = 1e-3;         ///< Adam (NRNS: 1e-4)
  double weight_decay = 1e-4;
  int hidden = 256;         ///< the GCN's width (NRNS: 256)
  int node_every = 4;       ///< a walk's explored node every this many steps
  int pair_every = 5;       ///< a view-goal pair every this many steps (NRNS: 5)
  /// The heads' pairs: "goal" (each view with its walk's goal) or "walk"
  /// (also with every later view of its walk, as NRNS pairs frames).
  std::string pairs = "goal";
};

/// "quick" (tests), "cpu" (2 cores, under half an hour) or "paper" (NRNS's
/// optimiser settings); throws navbench::Error naming the value otherwise.
NrnsPreset nrnsPreset(const std::string& name);
nlohmann::json nrnsPresetJson(const NrnsPreset& p);

/// How ghost validity is decided: from the agent's own depth (the `nrns`
/// row), or also by the simulator's navmesh as NRNS's code does (privileged).
enum class GhostValidity { Depth, Navmesh };
GhostValidity parseGhostValidity(const std::string& name);  ///< "depth" | "navmesh", else a named error
const char* ghostValidityName(GhostValidity v);

struct NrnsOptions {
  std::string model;      ///< model.json of a trained model
  int torch_threads = 1;
  GhostValidity ghost_validity = GhostValidity::Depth;
  float switch_threshold = 0.55f;  ///< the model's unless the options say otherwise
};

/// A trained model's manifest as the agent reads it.
struct NrnsManifest {
  int feature_dim = 0, hidden = 256;
  float ghost_feature = kGhostFeature;
  std::string encoder_hlm;              ///< relative to the model's directory
  std::string encoder_weights_fnv1a64;
  std::string weights_fnv1a64;          ///< nets.pt's
  NrnsPolicyConfig policy;
};
/// Reads PATH (model.json); navbench::Error naming the file and field for a
/// missing file, malformed JSON, another kind or a bad value.
NrnsManifest readNrnsManifest(const std::string& path);
/// The policy's settings as model.json records them.
nlohmann::json nrnsPolicyJson(const NrnsPolicyConfig& c);

/// Registry entries: `nrns` (ghosts from depth) and `nrns+navmesh` (‡, NRNS's
/// navmesh check as well). Both use pose (NRNS reads odometry: †).
agents::AgentInfo describeNrnsAgent(GhostValidity validity,
                                    std::function<std::shared_ptr<const agents::AgentModel>(const NrnsOptions&)> load,
                                    std::string default_model);

/// The model of `options` (model.json, nets.pt and the frozen encoder it
/// names, checked by hash). In the torch plugin.
std::shared_ptr<const agents::AgentModel> loadNrnsModel(const NrnsOptions& options);

struct NrnsTrainRequest {
  std::string demos_dir;  ///< a shortest-path set made in train homes
  std::string scenes;     ///< its homes
  std::string encoder;    ///< an HLM directory (its SMoG encoder is frozen)
  std::string out;
  NrnsPreset preset;
  /// The walker's odometry noise (NRNS's sensor: N(0, std) on each step's
  /// floor motion, from the true previous pose): the "w/ noise" model's.
  float pose_noise_std_m = 0.0f;
  uint64_t seed = 0;
  bool resume = false;
  int threads = 0, render_workers = 1;
  nlohmann::json provenance = nlohmann::json::object();
};

struct NrnsTrainResult {
  double seconds = 0.0;
  nlohmann::json held_out;  ///< the held-out homes' figures (model.json's)
  std::string model_json;
};

}  // namespace navbench::nrns

namespace navbench::demos {
class DemoFrames;
}

namespace navbench::nrns {

/// Trains NRNS's networks on `data` into request.out, model.json last;
/// resumable per epoch. In the torch plugin.
NrnsTrainResult trainNrns(const demos::DemoFrames& data, const NrnsTrainRequest& request);

}  // namespace navbench::nrns
