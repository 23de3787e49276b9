#pragma once
// A BC model directory's manifest, model.json (the directory: BcConfig.h):
// the one type that reads and writes its keys. `train bc_gru|bc_metric_map`
// writes it last; the agent reads it to find its encoder and presets. What
// the code hands on whole (provenance, ...) is kept as JSON text, so this
// header names no JSON type.
#include "agents/bc/BcConfig.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace navbench::bc {

/// One epoch of the training history.
struct BcEpoch {
  int epoch = 0;  ///< 1-based
  double loss = 0.0;
  double seconds = 0.0;
  double val_loss = std::numeric_limits<double>::quiet_NaN();  ///< NaN (written null) without validation
};

struct BcManifest {
  BcKind kind = BcKind::Gru;
  // "config"
  BcPreset preset;
  uint64_t seed = 0;
  std::optional<MetricMapConfig> map;  ///< bc_metric_map's
  int feature_dim = 0;                 ///< the encoder's feature size
  double inflection_coefficient = 1.0;
  // "encoder": the frozen one.
  std::string encoder_hlm;             ///< its HLM directory, relative to the model's
  std::string encoder_name = "smog";
  bool encoder_frozen = true;
  std::string encoder_weights_fnv1a64;
  std::string encoder_note =
      "FeudalNav's SMoG encoder trained in navbench's train homes (no ImageNet weights offline)";
  std::string weights_fnv1a64;         ///< net.pt's
  std::string deviations_from_paper = "{}";  ///< JSON text: {"KEY": {"here": .., "paper": ..}}
  // "data"
  std::string demos;                   ///< the set, by name
  std::string demos_manifest_fnv1a64 = "none";
  size_t trajectories = 0, steps = 0, train_trajectories = 0, held_out_trajectories = 0;
  std::vector<BcEpoch> history;
  double train_accuracy = 0.0;
  double held_out_accuracy = std::numeric_limits<double>::quiet_NaN();  ///< NaN (written null) with none held out
  double train_seconds = 0.0;
  bool resumed = false;
  /// The checkpoint's epoch a resume started after (0: none); absent in models trained before it was recorded.
  std::optional<int> resumed_from_epoch;
  std::string git_revision = "unknown";
  std::string provenance = "{}";       ///< JSON text
  double seconds_this_session = 0.0;
  /// JSON text: the keys this type does not model (notes added by hand), kept as they are.
  std::string extras = "{}";
};

/// The manifest as model.json's text (2-space indented, newline-terminated).
std::string bcManifestText(const BcManifest& m);
/// Parses model.json's text; `source` names it in errors. Throws
/// navbench::Error naming the source and the field path for malformed JSON,
/// a kind that is not BC's, or a missing or mistyped field.
BcManifest parseBcManifest(const std::string& text, const std::string& source);
/// Reads PATH (a model.json).
BcManifest readBcManifest(const std::string& path);
/// Writes PATH atomically.
void writeBcManifest(const std::string& path, const BcManifest& m);

}  // namespace navbench::bc
