#pragma once
// The behaviour-cloning baselines of NRNS's Table 1 (torch-free header):
//  - bc_gru: frozen image features of the current frame and the goal, each
//    through a shared Linear -> 256 + ReLU, with a previous-action embedding
//    (-> 32); a 2-layer GRU (dropout 0.2), then Linear -> 4 actions.
//  - bc_metric_map: an egocentric occupancy map (MetricMap.h, from depth and
//    the ground-truth pose) encoded by a small ResNet -> 128, concatenated
//    with the current and goal features (Linear -> 128 each) and the
//    previous-action embedding; an MLP -> 4. No GRU. Reads pose: its rows
//    carry a dagger in tables.
// Image features come from the FeudalNav model's frozen SMoG encoder
// (trained in navbench's train homes: ImageNet weights cannot be had here).
// Both learn from shortest-path demonstrations (demos/ShortestPathDemos.h)
// with inflection-weighted cross-entropy.
//
// A model directory (`navbench train bc_gru|bc_metric_map`):
//   encoder/              the frozen encoder's HLM directory (copied)
//   net.pt                the network
//   model.json            the manifest (written last)
#include "agents/AgentRegistry.h"
#include "agents/bc/MetricMap.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>

namespace navbench::bc {

enum class BcKind { Gru, MetricMap };
const char* bcKindName(BcKind kind);  ///< "bc_gru", "bc_metric_map"
/// Inverse of bcKindName; navbench::Error naming the value otherwise.
BcKind parseBcKind(const std::string& name);

/// Output classes, in the network's order.
enum BcAction : int { kStop = 0, kForward = 1, kLeft = 2, kRight = 3 };
/// Previous-action tokens: kStartToken before the first step, else 1 + BcAction.
inline constexpr int kStartToken = 0;
inline constexpr int kActionTokens = 5;

struct BcPreset {
  std::string name;
  int epochs = 40;
  int batch = 16;          ///< episodes per batch (bc_gru) or steps per batch (bc_metric_map)
  double lr = 1e-3;        ///< Adam (NRNS: 1e-4)
  int hidden = 256;        ///< projection and GRU width
  int map_width = 16;      ///< the map ResNet's first-stage channels
  /// bc_metric_map: trains on the first N trajectories only (0 = all):
  /// every step's 240x240 map is held in memory (57.6 KB each).
  int max_trajectories = 0;
};

/// "quick" (tests), "cpu" (2 cores, <= 30 minutes) or "paper"; throws
/// navbench::Error otherwise.
BcPreset bcPreset(const std::string& name, BcKind kind);
nlohmann::json bcPresetJson(const BcPreset& p);
BcPreset bcPresetFromJson(const nlohmann::json& j);
nlohmann::json metricMapConfigJson(const MetricMapConfig& c);
MetricMapConfig metricMapConfigFromJson(const nlohmann::json& j);

/// Inflection weights of an action sequence (VLN-CE's, as NRNS trains BC):
/// a step whose action differs from the previous one (the first step
/// included) weighs `coefficient`, any other step 1; the coefficient is
/// steps / inflections over the whole set (computed by the caller).
std::vector<float> inflectionWeights(const std::vector<int>& actions, float coefficient);

struct BcOptions {
  BcKind kind = BcKind::Gru;
  std::string model;      ///< model.json of a trained model
  int torch_threads = 1;  ///< intra-op threads per evaluation worker
};

/// The registry entry of `kind`: option model (default `default_model`) and
/// torch_threads; bc_metric_map says uses_pose. `load` builds the model.
agents::AgentInfo describeBcAgent(BcKind kind,
                                  std::function<std::shared_ptr<const agents::AgentModel>(const BcOptions&)> load,
                                  std::string default_model);

struct BcTrainRequest {
  std::string demos_dir;  ///< a shortest-path set
  std::string scenes;     ///< its train homes (frames are re-rendered)
  std::string encoder;    ///< an HLM model directory (its SMoG encoder is frozen)
  std::string out;
  BcKind kind = BcKind::Gru;
  BcPreset preset;
  MetricMapConfig map;
  uint64_t seed = 0;
  bool resume = false;
  int threads = 0;
  int render_workers = 1;
  nlohmann::json provenance = nlohmann::json::object();
};

struct BcTrainResult {
  double train_accuracy = 0.0, held_out_accuracy = 0.0;  ///< per step, argmax vs the follower's action
  double seconds = 0.0;
  std::string model_json;
};

}  // namespace navbench::bc

namespace navbench::demos {
class DemoFrames;
}

namespace navbench::bc {

/// Trains request.kind on `data` (a shortest-path set's steps; frames are
/// re-rendered) into request.out, model.json last; resumable per epoch.
/// Throws navbench::Error for an exploration set or a bad encoder
/// directory. In the torch plugin.
BcTrainResult trainBc(const demos::DemoFrames& data, const BcTrainRequest& request);

/// The model of `options` (its model.json, net.pt and the frozen encoder it
/// names, checked by hash). In the torch plugin.
std::shared_ptr<const agents::AgentModel> loadBcModel(const BcOptions& options);

}  // namespace navbench::bc
