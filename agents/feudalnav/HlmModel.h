#pragma once
// FeudalNav's high-level manager as a trained model: what `navbench train
// hlm` builds (presets, request, result) and what a trained model directory
// offers its users (an encoder per latent space, learn/LatentEncoder.h, and
// the isomap imitator). Torch-free header: the CLI includes it; the torch
// code behind it lives in the plugin (tiers.cmake, train/).
//
// A model directory:
//   clusters.json                 the keypoint clusters the positives come from
//   smog/ [moco/]                 encoder weights (encoder.pt), their manifest (model.json,
//                                 learn/LatentEncoder.h), training record (encoder.json), checkpoints
//   features.f32                  SMoG features of every decision (N x 128 float32, set order)
//   isomap.json                   the landmark Isomap fit (landmarks, stages' seconds)
//   imitator.pt                   the 128 -> 256 -> 2 MLP
//   model.json                    the manifest (written last: its presence means done)
#include "learn/LatentEncoder.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace navbench::feudalnav {

struct HlmPreset {
  std::string name;
  int width = 128, height = 96;  ///< encoder input (RGB)
  int resnet_width = 64;         ///< ResNet-18's first-stage channels (64 = the paper's)
  int hidden = 2048;             ///< projector and predictor hidden width
  int pairs = 16;                ///< positive pairs per batch (two frames of one cluster each)
  int smog_epochs = 50;
  int moco_epochs = 50;          ///< --baselines only
  int groups = 3000;             ///< SMoG's K
  int reinit_every = 300;        ///< iterations between k-means re-initialisations of the groups
  int moco_queue = 4096;
  double lr = 1e-4;              ///< Adam, every network (the paper's)
  int imitator_epochs = 2000, imitator_batch = 32;
  double imitator_lr = 1e-4;
  int isomap_landmarks = 2000, isomap_neighbours = 10;
  /// Map levers, not in the paper (0: off; written to a manifest only when on):
  /// SMoG's loss gains instance_weight x InfoNCE(p, z') over the batch
  /// (learn::batchInfoNce), and with temporal_window > 0 every training
  /// trajectory's consecutive runs of that many decisions are positives
  /// beside the keypoint clusters (pose-free: only the step order is read).
  double instance_weight = 0.0;
  int temporal_window = 0;
};

/// "quick" (tests: minutes), "cpu" (2 cores, sized in the README) or
/// "paper" (the paper's settings, for a GPU). Throws navbench::Error otherwise.
HlmPreset hlmPreset(const std::string& name);
/// The preset's settings as JSON (model.json "config"; resume checks them).
nlohmann::json hlmPresetJson(const HlmPreset& preset);
/// Back from hlmPresetJson's JSON; throws navbench::Error naming a missing
/// or mistyped field.
HlmPreset hlmPresetFromJson(const nlohmann::json& config);
/// Throws navbench::Error naming the field for a map lever out of range.
void checkHlmLevers(const HlmPreset& preset);

struct HlmTrainRequest {
  std::string demos_dir, out;
  HlmPreset preset;
  uint64_t seed = 0;
  bool resume = false;
  bool baselines = false;        ///< also train MoCo (viz latent compares it)
  int threads = 0;               ///< torch intra-op threads (0 = one per core)
  int render_workers = 1;
  /// Per decision of the set (DemoFrames order): its keypoint cluster id,
  /// unique within the set (-1: none).
  std::vector<int> cluster_of;
  std::vector<std::string> held_out_homes;  ///< never trained on
  nlohmann::json clusters_summary = nlohmann::json::object();  ///< clusters.json's figures
  nlohmann::json provenance = nlohmann::json::object();
};

struct HlmTrainResult {
  nlohmann::json stages = nlohmann::json::object();  ///< per stage: seconds and its figures
  double imitator_r2 = 0.0;                          ///< on held-out frames of the training homes
  std::string model_json;
};

/// The isomap imitator: features to 2-D map coordinates (standardised units).
class IsomapImitator {
 public:
  virtual ~IsomapImitator() = default;
  /// `count` features of `dimension` floats -> count x 2 floats.
  virtual void project(const float* features, size_t count, std::vector<float>& out) = 0;
};

/// A trained model's imitator (MODEL_DIR/imitator.pt), torch using `threads`
/// threads (0: one per core). Its encoder is learn::loadLatentEncoder(MODEL_DIR,
/// "smog"). Throws navbench::Error naming a missing or unreadable file.
std::unique_ptr<IsomapImitator> loadIsomapImitator(const std::string& model_dir, int threads);

/// The manifest of MODEL_DIR/NAME/encoder.json (learn/LatentEncoder.h) for an
/// encoder trained with `preset`: SMoG's network has a predictor, MoCo's not.
learn::LatentEncoderManifest hlmEncoderManifest(const HlmPreset& preset, uint64_t seed, bool smog);

}  // namespace navbench::feudalnav
