#pragma once
// What the navbench CLI calls in libnavbench_torch.so, the plugin that holds
// everything built on libtorch. The CLI loads it only for commands that
// need torch (apps/TorchPlugin.h), so the others start without loading
// libtorch (about 0.5 s per process). Torch-free header.
#include "learn/ClickTraining.h"

namespace navbench::learn {

struct TorchEntryPoints {
  int version = 1;  ///< bumped when the table changes; checked by the loader
  ClickTrainResult (*trainClickNet)(const demos::DemoFrames& data, const ClickTrainRequest& request,
                                    const std::function<void(int)>& after_epoch) = nullptr;
};

inline constexpr int kTorchEntryPointsVersion = 1;

}  // namespace navbench::learn

/// The plugin's one exported symbol.
extern "C" const navbench::learn::TorchEntryPoints* navbench_torch_entry_points();
