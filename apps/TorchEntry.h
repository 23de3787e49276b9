#pragma once
// What the navbench CLI calls in libnavbench_torch.so, the plugin that holds
// everything built on libtorch (learn/ and the learned agents' torch code).
// The CLI loads it only for commands that need torch (apps/TorchPlugin.h),
// so the others start without loading libtorch (about 0.5 s per process).
// Torch-free header.
#include "agents/bc/BcConfig.h"
#include "agents/feudalnav/FeudalNavAgent.h"
#include "agents/feudalnav/FeudalNavTraining.h"
#include "agents/feudalnav/HlmTraining.h"
#include "learn/ClickTraining.h"

#include <memory>
#include <string>

namespace navbench::app {

struct TorchEntryPoints {
  int version = 4;  ///< bumped when the table changes; checked by the loader
  learn::ClickTrainResult (*trainClickNet)(const demos::DemoFrames& data, const learn::ClickTrainRequest& request,
                                           const std::function<void(int)>& after_epoch) = nullptr;
  feudalnav::HlmTrainResult (*trainHlm)(const demos::DemoFrames& data,
                                        const feudalnav::HlmTrainRequest& request) = nullptr;
  std::unique_ptr<feudalnav::LatentEncoder> (*loadLatentEncoder)(const std::string& model_dir,
                                                                 const std::string& name, int threads) = nullptr;
  std::unique_ptr<feudalnav::IsomapImitator> (*loadIsomapImitator)(const std::string& model_dir,
                                                                   int threads) = nullptr;
  feudalnav::WayNetTrainResult (*trainWayNet)(const demos::DemoFrames& data,
                                              const feudalnav::WayNetTrainRequest& request) = nullptr;
  feudalnav::WorkerTrainResult (*trainWorker)(const demos::DemoFrames& data,
                                              const feudalnav::WorkerTrainRequest& request) = nullptr;
  std::shared_ptr<const agents::AgentModel> (*loadFeudalNav)(const feudalnav::FeudalNavOptions& options) = nullptr;
  bc::BcTrainResult (*trainBc)(const demos::DemoFrames& data, const bc::BcTrainRequest& request) = nullptr;
  std::shared_ptr<const agents::AgentModel> (*loadBc)(const bc::BcOptions& options) = nullptr;
};

inline constexpr int kTorchEntryPointsVersion = 4;

}  // namespace navbench::app

/// The plugin's one exported symbol.
extern "C" const navbench::app::TorchEntryPoints* navbench_torch_entry_points();
