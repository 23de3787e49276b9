#pragma once
// FeudalNav's training pipelines, stage by stage, each kept by --resume:
//  - trainHlmModel: the high-level manager (keypoint clusters, kept when
//    clusters.json exists and matches the set, then HlmTraining.h's stages);
//  - trainFeudalNavModel: the whole agent (the HLM, trained or copied, the
//    WayNets, the Cl worker, the goal thresholds calibrated on train-home
//    episodes, and the manifest, written last);
//  - trainClickNetModel: the click network (ClickTraining.h).
// Each reads its demonstration set and the train homes it was made in (a
// test home is refused by its mesh hash) and prints a one-line summary.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace navbench::feudalnav {

struct TrainHlmOptions {
  std::string demos, scenes, out, preset = "quick";
  int threads = 0, workers = 1, hold_out_every = 10, groups = 0, smog_epochs = 0;
  double instance_weight = 0.0;  ///< HlmPreset's map levers (0: off)
  int temporal_window = 0;
  int isomap_neighbours = 0;     ///< 0: the preset's
  uint64_t seed = 0;
  bool resume = false, baselines = false;
  nlohmann::json provenance = nlohmann::json::object();  ///< recorded in the manifest
};

/// Clusters (or reuses clusters.json) and trains the HLM into o.out. Throws
/// navbench::Error for bad options, data or a directory holding another run.
void trainHlmModel(const TrainHlmOptions& o);

struct TrainFeudalNavOptions {
  std::string demos, scenes, out, preset = "quick", hlm, waynets = "agent";
  double frame_fraction = 0.0;  ///< 0: the preset's
  std::string waynet_head;      ///< regression or heatmap; empty: the preset's (regression)
  int threads = 0, workers = 1, episodes = 0;
  uint64_t seed = 0;
  bool resume = false;
  nlohmann::json provenance = nlohmann::json::object();
};

/// FeudalNav end to end into o.out (layout in FeudalNavConfig.h).
void trainFeudalNavModel(const TrainFeudalNavOptions& o);

struct TrainClickNetOptions {
  std::string demos, scenes, out, preset = "quick";
  int epochs = 0, threads = 0, workers = 1;
  uint64_t seed = 0;
  bool resume = false;
  nlohmann::json provenance = nlohmann::json::object();
};

/// The click network into o.out.
void trainClickNetModel(const TrainClickNetOptions& o);

}  // namespace navbench::feudalnav
