#pragma once
// The click network: predicts the expert's click (u/W, v/H) from the RGB-D
// frame it was made on. It is the smallest end-to-end use of learn/ (frames
// rendered from a demonstration set, the Trainer, checkpoints, model.json)
// and the proof that a network learns from navbench's demonstrations.
// Torch-free header: the CLI includes it without torch's headers.
#include "core/Error.h"
#include "demos/FrameLoader.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace navbench::feudalnav {

struct ClickNetPreset {
  std::string name;
  std::string arch;        ///< "tiny" (three convolutions) or "resnet18"
  int resnet_width = 32;   ///< first-stage channels of the ResNet-18
  int width = 64, height = 48;  ///< input frame size
  int epochs = 1, batch = 32;
  double lr = 1e-3;        ///< Adam
};

/// "quick" (tiny net, 64x48, a minute on the quick set), "cpu" (half-width
/// ResNet-18 at 128x96) or "paper" (full-width ResNet-18 at 256x192, for a
/// GPU). Throws navbench::Error naming the preset otherwise.
inline ClickNetPreset clickNetPreset(const std::string& name) {
  if (name == "quick") return {"quick", "tiny", 0, 64, 48, 30, 32, 2e-3};
  if (name == "cpu") return {"cpu", "resnet18", 32, 128, 96, 8, 16, 1e-3};
  if (name == "paper") return {"paper", "resnet18", 64, 256, 192, 30, 64, 1e-3};
  fail("unknown click-net preset '{}' (expected quick, cpu or paper)", name);
}

struct ClickTrainRequest {
  std::string demos_dir;   ///< the set (its manifest is hashed into model.json)
  std::string out;         ///< model directory
  ClickNetPreset preset;
  uint64_t seed = 0;
  bool resume = false;
  int threads = 0;         ///< torch intra-op threads (0 = one per core)
  int render_workers = 1;  ///< frame-rendering threads
  nlohmann::json provenance = nlohmann::json::object();  ///< the caller's (revision, host, ...)
};

struct ClickTrainResult {
  int resumed_epochs = 0;        ///< epochs found done in a checkpoint
  std::vector<double> losses;    ///< mean training loss per epoch, all sessions
  double baseline = 0.0;         ///< loss of always answering the mean click
  std::vector<double> held_out_losses;  ///< per epoch, on the held-out trajectories (every sixth)
  double held_out_baseline = 0.0;       ///< the training mean click's loss on them
  double wall_seconds = 0.0;     ///< training time over all sessions
  std::string model_json;        ///< path of the manifest written
};

/// Trains (or resumes) the click network on `data` less every sixth
/// trajectory, which is held out and measured after each epoch, and writes
/// model.pt and model.json into request.out. `after_epoch(epoch)`
/// runs after each checkpoint. Throws navbench::Error for a bad request, a
/// directory holding another run, or a non-finite loss.
ClickTrainResult trainClickNet(const demos::DemoFrames& data, const ClickTrainRequest& request,
                               const std::function<void(int)>& after_epoch = {});

}  // namespace navbench::feudalnav
