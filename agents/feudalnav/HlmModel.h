#pragma once
// FeudalNav's high-level manager as a trained model: what `navbench train
// hlm` builds (presets, request, result) and what a trained model directory
// offers its users (an encoder per latent space, the isomap imitator).
// Torch-free header: the CLI includes it; the torch code behind it lives in
// the plugin (agents/feudalnav/hlm.cmake).
//
// A model directory:
//   clusters.json                 the keypoint clusters the positives come from
//   smog/ [moco/]                 encoder weights (encoder.pt) and checkpoints
//   features.f32                  SMoG features of every decision (N x 128 float32, set order)
//   isomap.json                   the landmark Isomap fit (landmarks, stages' seconds)
//   imitator.pt                   the 128 -> 256 -> 2 MLP
//   model.json                    the manifest (written last: its presence means done)
#include "demos/FrameLoader.h"

#include <nlohmann/json.hpp>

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
};

/// "quick" (tests: minutes), "cpu" (2 cores, sized in the README) or
/// "paper" (the paper's settings, for a GPU). Throws navbench::Error otherwise.
HlmPreset hlmPreset(const std::string& name);
/// The preset's settings as JSON (model.json "config"; resume checks them).
nlohmann::json hlmPresetJson(const HlmPreset& preset);
/// Back from hlmPresetJson's JSON; throws navbench::Error naming a missing
/// or mistyped field.
HlmPreset hlmPresetFromJson(const nlohmann::json& config);

/// Homes held out of HLM training for Fig. 3 and the MPM figure: of the
/// set's scene ids in sorted order, every `every`-th (index % every ==
/// every - 1). These are train homes: test homes are never seen.
std::vector<std::string> heldOutHomes(const std::vector<demos::Trajectory>& trajectories, int every = 10);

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

/// A latent space of a trained model: frames (FrameBatch, RGB used) to
/// L2-normalised features.
class LatentEncoder {
 public:
  virtual ~LatentEncoder() = default;
  virtual int dimension() const = 0;
  virtual int width() const = 0;   ///< the input size frames must be rendered at
  virtual int height() const = 0;
  /// count x dimension floats, row-major, replacing `out`.
  virtual void encode(const demos::FrameBatch& batch, std::vector<float>& out) = 0;
};

/// The isomap imitator: features to 2-D map coordinates (standardised units).
class IsomapImitator {
 public:
  virtual ~IsomapImitator() = default;
  /// `count` features of `dimension` floats -> count x 2 floats.
  virtual void project(const float* features, size_t count, std::vector<float>& out) = 0;
};

/// The encoders a model directory can give: "smog", "moco" (trained with
/// --baselines) and "random_init" (a ResNet-18 of the same shape with
/// seeded random weights: ImageNet weights cannot be had offline).
inline const std::vector<std::string>& latentEncoderNames() {
  static const std::vector<std::string> names = {"smog", "moco", "random_init"};
  return names;
}

}  // namespace navbench::feudalnav
