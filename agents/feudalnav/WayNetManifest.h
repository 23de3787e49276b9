#pragma once
// The manifests, model.json, of a FeudalNav model's lower tiers: each
// WayNet's (waynet-MAP-INPUT/) and the Cl worker's (worker-cl/); the one
// types that read and write their keys. `train feudalnav` writes each last in
// its directory (its presence means the tier is trained); the agent and the
// pipeline's resume read them. The two share their shape but for "config" and
// "data". What the code hands on whole (figures, provenance, ...) is kept as
// JSON text, so this header names no JSON type.
#include "agents/feudalnav/FeudalNavConfig.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace navbench::feudalnav {

/// What both tiers' manifests hold.
struct TierManifest {
  std::string weights;                        ///< the weights' file, in the manifest's directory
  std::string weights_fnv1a64;
  uint64_t seed = 0;                          ///< config.seed
  std::string deviations_from_paper = "{}";   ///< JSON text: {"KEY": {"here": .., "paper": ..}}
  std::string demos;                          ///< data.demos: the set, by name
  std::string demos_manifest_fnv1a64 = "none";
  size_t train_decisions = 0;
  std::vector<std::string> held_out_homes;    ///< never trained on
  std::string figures = "{}";                 ///< JSON text: the held-out figures and training curves
  std::string git_revision = "unknown";
  std::string provenance = "{}";              ///< JSON text
  /// JSON text: the keys these types do not model (notes added by hand), kept as they are.
  std::string extras = "{}";
};

struct WayNetManifest : TierManifest {
  WayNetManifest() { weights = "waynet.pt"; }
  WayNetPreset preset;
  WayNetInput input = WayNetInput::RgbdM;
  std::optional<MpmVariant> map = MpmVariant::Heat;  ///< nullopt: "none"
  int channels = 0;                                  ///< as written: wayNetChannels(input)
  std::string output = "sigmoid (u / 640, v / 480)", loss = "mse";
  std::string hlm;                                   ///< data.hlm: the HLM directory it learned on, relative to this one
  size_t decisions_per_epoch = 0;
};

struct WorkerManifest : TierManifest {
  WorkerManifest() { weights = "worker.pt"; }
  WorkerPreset preset;
  int frame_width = 0, frame_height = 0;             ///< the frames its depth input came from, pixels
  std::string layers = "depth head d->256, waypoint head 2->32, trunk 288->128->3, PReLU";
  std::string loss = "class-weighted cross-entropy";
  std::string label = "the decision's first action (forward, left, right)";
};

/// The manifest as model.json's text (2-space indented, newline-terminated).
std::string wayNetManifestText(const WayNetManifest& m);
std::string workerManifestText(const WorkerManifest& m);
/// Parses model.json's text; `source` names it in errors. Throws
/// navbench::Error naming the source and the field path for malformed JSON,
/// another kind of model, or a missing or mistyped field.
WayNetManifest parseWayNetManifest(const std::string& text, const std::string& source);
WorkerManifest parseWorkerManifest(const std::string& text, const std::string& source);
/// Reads PATH (a model.json).
WayNetManifest readWayNetManifest(const std::string& path);
WorkerManifest readWorkerManifest(const std::string& path);
/// Writes PATH atomically.
void writeWayNetManifest(const std::string& path, const WayNetManifest& m);
void writeWorkerManifest(const std::string& path, const WorkerManifest& m);

}  // namespace navbench::feudalnav
