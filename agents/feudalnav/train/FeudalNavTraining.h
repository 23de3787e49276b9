#pragma once
// `navbench train feudalnav`'s torch stages after the high-level manager
// (torch-free header; the definitions are in the plugin):
//  - trainWayNet: one WayNet variant on the demonstrations' (frame, map
//    view) -> click pairs, the map of each trajectory built along it by the
//    trained HLM exactly as the agent builds it; held-out homes scored in
//    pixels at 640x480 against always clicking the centre (Figure 4), and a
//    picture of predicted (blue) and expert (orange) clicks;
//  - trainWorker: the Cl worker on (depth, click) -> first action, with
//    class-weighted cross-entropy.
// Both checkpoint every epoch (learn/Trainer.h) and resume.
#include "agents/feudalnav/FeudalNavConfig.h"
#include "demos/FrameLoader.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace navbench::feudalnav {

struct WayNetTrainRequest {
  std::string demos_dir;
  std::string out;      ///< the WayNet's directory
  std::string hlm_dir;  ///< the trained HLM (features.f32, imitator.pt, model.json's config.mpm)
  WayNetPreset preset;
  std::optional<MpmVariant> map;  ///< set exactly when the input is a -M variant
  WayNetInput input = WayNetInput::RgbdM;
  std::vector<int> cluster_of;    ///< C: per decision, clusters.json's (set-unique) cluster id
  std::vector<std::string> held_out_homes;  ///< never trained on; scored
  uint64_t seed = 0;
  bool resume = false;
  int threads = 0, render_workers = 1;
  nlohmann::json provenance = nlohmann::json::object();
};

struct WayNetTrainResult {
  nlohmann::json figures = nlohmann::json::object();  ///< pixel errors, losses, seconds
  std::string model_json;
};

/// Trains (or resumes) one WayNet; writes waynet.pt, figure4.png and
/// model.json (last). Throws navbench::Error for a bad request, a directory
/// holding another run (without resume) or a non-finite loss.
WayNetTrainResult trainWayNet(const demos::DemoFrames& data, const WayNetTrainRequest& request);

struct WorkerTrainRequest {
  std::string demos_dir, out;
  WorkerPreset preset;
  int frame_width = 96, frame_height = 72;  ///< frames rendered at WayNet's size, as the agent sees them
  std::vector<std::string> held_out_homes;
  uint64_t seed = 0;
  bool resume = false;
  int threads = 0, render_workers = 1;
  nlohmann::json provenance = nlohmann::json::object();
};

struct WorkerTrainResult {
  nlohmann::json figures = nlohmann::json::object();  ///< accuracy per class, losses, seconds
  std::string model_json;
};

/// Trains (or resumes) the Cl worker; writes worker.pt and model.json.
WorkerTrainResult trainWorker(const demos::DemoFrames& data, const WorkerTrainRequest& request);

/// The worker's class of a demonstration action: 0 forward, 1 left, 2
/// right; -1 for anything else (stop).
int workerClassOf(int action);

}  // namespace navbench::feudalnav
