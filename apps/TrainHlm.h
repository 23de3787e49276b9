#pragma once
// `navbench train hlm` as functions, for `navbench train feudalnav`'s first
// stage and for the WayNets that read the keypoint clusters (C maps).
#include "demos/FrameLoader.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace navbench::app {

struct TrainHlmOptions {
  std::string demos, scenes, out, preset = "quick";
  int threads = 0, workers = 1, hold_out_every = 10, groups = 0, smog_epochs = 0;
  uint64_t seed = 0;
  bool resume = false, baselines = false;
};

/// Clusters (or reuses clusters.json) and trains the HLM into o.out.
void trainHlmModel(const TrainHlmOptions& o);

/// clusters.json, read back; throws naming the file unless it describes
/// exactly this set (same manifest, every trajectory, in order).
nlohmann::json readClusters(const std::filesystem::path& path, const std::string& demos_dir,
                            const demos::DemoFrames& data);

/// Per decision, a cluster id unique within the set, numbered by first
/// appearance: ids of clusters.json are per trajectory, or per home when it
/// shared centres.
std::vector<int> globalClusterIds(const nlohmann::json& clusters, const demos::DemoFrames& data);

}  // namespace navbench::app
