#pragma once
// A trained HLM directory's manifest, model.json (the directory: HlmModel.h):
// the one type that reads and writes its keys. `train hlm` writes it last
// (its presence means the HLM is complete); the agent, `train feudalnav` and
// the HLM figures read it. What the code hands on whole (the stages' figures,
// provenance, ...) is kept as JSON text, so this header names no JSON type.
#include "agents/feudalnav/HlmModel.h"
#include "agents/feudalnav/MemoryProxyMap.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace navbench::feudalnav {

struct HlmManifest {
  // "config": the training settings and what the networks are.
  HlmPreset preset;
  uint64_t seed = 0;
  std::string encoder_arch = "resnet18", encoder_input = "rgb [0,1]",
              encoder_feature = "L2-normalised projector output";
  int feature_dimension = 128;
  double smog_momentum = 0.99, smog_beta = 0.99, smog_tau = 0.1;
  std::string smog_optimizer = "adam";
  double moco_momentum = 0.99, moco_tau = 0.2;
  bool moco_trained = false;                 ///< --baselines
  std::vector<int> imitator_layers = {128, 256, 2};
  std::string imitator_activation = "relu", imitator_loss = "mse",
              imitator_output = "standardised isomap coordinates (1 unit = 1 SD)";
  /// The calibrated map WayNet learns on; absent in HLMs trained before it was.
  std::optional<MemoryProxyMapConfig> mpm;
  std::string deviations_from_paper = "{}";  ///< JSON text: {"KEY": {"here": .., "paper": ..}}
  // "data": the demonstrations.
  std::string demos;                         ///< the set, by name
  std::string demos_manifest_fnv1a64 = "none";
  size_t decisions = 0, train_decisions = 0;
  std::vector<std::string> held_out_homes;   ///< never trained on
  /// JSON text: the keypoint clusters' figures (clusters.json's summary).
  std::string clusters = "{}";
  /// The clusters' matcher alpha when `clusters` records one; when set, it is
  /// what the written "clusters" says.
  std::optional<double> cluster_alpha;
  std::string stages = "{}";                 ///< JSON text: per stage, its seconds and figures
  double imitator_r2 = 0.0;                  ///< on held-out frames; NaN (written null) when none
  std::string git_revision = "unknown";
  std::string provenance = "{}";             ///< JSON text
  /// JSON text: the keys this type does not model (notes added by hand), kept as they are.
  std::string extras = "{}";
};

/// The manifest as model.json's text (2-space indented, newline-terminated).
std::string hlmManifestText(const HlmManifest& m);
/// Parses model.json's text; `source` names it in errors. Throws
/// navbench::Error naming the source and the field path for malformed JSON,
/// another kind of model, or a missing or mistyped field.
HlmManifest parseHlmManifest(const std::string& text, const std::string& source);
/// Reads PATH (an HLM's model.json).
HlmManifest readHlmManifest(const std::string& path);
/// Writes PATH atomically.
void writeHlmManifest(const std::string& path, const HlmManifest& m);

}  // namespace navbench::feudalnav
