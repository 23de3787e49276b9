// `navbench train hlm --demos DIR --scenes DIR --out MODEL_DIR
//  [--preset quick|cpu|paper] [--baselines] [--hold-out-every N] [--seed S]
//  [--threads K] [--workers W] [--resume]`: FeudalNav's high-level manager,
// stage by stage: keypoint clusters (clusters.json, kept when it exists and
// matches the set) -> SMoG (-> MoCo) -> features -> landmark Isomap ->
// imitator (agents/feudalnav/HlmTraining.h, in the torch plugin).
#include "agents/feudalnav/HlmModel.h"
#include "apps/Commands.h"
#include "apps/HlmClusters.h"
#include "apps/TrainHlm.h"
#include "apps/TorchPlugin.h"
#include "apps/TrainHomes.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "eval/RunDirectory.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

namespace navbench::app {

namespace fs = std::filesystem;

nlohmann::json readClusters(const fs::path& path, const std::string& demos_dir, const demos::DemoFrames& data) {
  nlohmann::json j;
  try {
    std::ifstream in(path);
    j = nlohmann::json::parse(in);
    const fs::path manifest = fs::path(demos_dir) / "manifest.json";
    const std::string hash = fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none");
    if (j.at("demos").at("manifest_fnv1a64").get<std::string>() != hash)
      fail("'{}' was made from another demonstration set (manifest {} vs {}): remove it or pick another --out",
           path.string(), j["demos"]["manifest_fnv1a64"].get<std::string>(), hash);
    const auto& per = j.at("per_trajectory");
    if (per.size() != data.trajectories().size())
      fail("'{}' clusters {} trajectories, the set has {} (made with --limit-*?)", path.string(), per.size(),
           data.trajectories().size());
    for (size_t t = 0; t < per.size(); ++t)
      if (per[t].at("cluster_of").size() != data.trajectories()[t].decisions.size())
        fail("'{}': trajectory {} has {} cluster ids for {} decisions", path.string(), t, per[t]["cluster_of"].size(),
             data.trajectories()[t].decisions.size());
  } catch (const nlohmann::json::exception& e) {
    fail("'{}': malformed clusters file: {}", path.string(), e.what());
  }
  return j;
}

std::vector<int> globalClusterIds(const nlohmann::json& clusters, const demos::DemoFrames& data) {
  const bool shared = clusters.value("share_per_home", false);
  std::map<std::pair<std::string, int>, int> global;  // (trajectory or home, local id) -> id
  std::vector<int> out;
  out.reserve(data.size());
  const auto& per = clusters["per_trajectory"];
  for (size_t t = 0; t < per.size(); ++t) {
    const std::string group = shared ? data.trajectories()[t].scene_id : std::to_string(t);
    for (int id : per[t]["cluster_of"].get<std::vector<int>>())
      out.push_back(id < 0 ? -1 : global.emplace(std::make_pair(group, id), static_cast<int>(global.size())).first->second);
  }
  return out;
}

void trainHlmModel(const TrainHlmOptions& o) {
  feudalnav::HlmTrainRequest r;
  r.preset = feudalnav::hlmPreset(o.preset);
  if (o.groups < 0 || o.smog_epochs < 0) fail("--groups and --smog-epochs must be positive (0 = the preset's)");
  if (o.groups > 0) r.preset.groups = o.groups;
  if (o.smog_epochs > 0) r.preset.smog_epochs = o.smog_epochs;
  if (o.hold_out_every < 2) fail("--hold-out-every must be at least 2, got {}", o.hold_out_every);
  r.demos_dir = o.demos;
  r.out = o.out;
  r.seed = o.seed;
  r.resume = o.resume;
  r.baselines = o.baselines;
  r.threads = o.threads;
  r.render_workers = o.workers;
  r.provenance = nlohmann::json::parse(eval::processProvenanceJson());
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  r.held_out_homes = feudalnav::heldOutHomes(trajectories, o.hold_out_every);
  std::map<std::string, demos::FrameScene> scenes = loadFrameScenes(o.scenes, trajectories);
  const demos::DemoFrames data(std::move(trajectories), std::move(scenes));

  // Stage 1: the keypoint clusters (matcher defaults: ORB, the calibrated alpha).
  const fs::path clusters_path = fs::path(o.out) / "clusters.json";
  double cluster_seconds = 0.0;
  if (fs::exists(clusters_path) && !o.resume && fs::exists(fs::path(o.out) / "model.json"))
    fail("'{}' already holds a trained HLM: pass --resume to reuse it, or pick another directory", o.out);
  if (!fs::exists(clusters_path)) {
    std::fprintf(stderr, "train hlm: clusters ...\n");
    ClustersOptions co;
    co.demos = o.demos;
    co.scenes = o.scenes;
    co.out = o.out;
    co.threads = o.threads;
    co.quiet = true;
    const auto tc = std::chrono::steady_clock::now();
    clusterDemos(co);
    cluster_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
  } else {
    std::fprintf(stderr, "train hlm: clusters: using %s\n", clusters_path.c_str());
  }
  const nlohmann::json clusters = readClusters(clusters_path, o.demos, data);
  r.cluster_of = globalClusterIds(clusters, data);
  for (const char* key : {"alpha", "detector", "max_features", "frame_size", "share_per_home",
                          "clusters_per_315_frames", "purity", "clusters", "frames"})
    if (clusters.contains(key)) r.clusters_summary[key] = clusters[key];
  r.clusters_summary["seconds"] =
      cluster_seconds > 0 ? cluster_seconds : clusters.at("timing").value("wall_seconds", 0.0);

  const feudalnav::HlmTrainResult res = torchPlugin().trainHlm(data, r);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("hlm (%s): clusters %.1f per 315 frames at purity %.3f; imitator R^2 %.3f on held-out frames; ",
              r.preset.name.c_str(), clusters.value("clusters_per_315_frames", 0.0), clusters.value("purity", 0.0),
              res.imitator_r2);
  std::printf("stage seconds: clusters %.0f", r.clusters_summary["seconds"].get<double>());
  for (const char* stage : {"smog", "moco", "features", "isomap", "imitator", "mpm_calibration"})
    if (res.stages.contains(stage)) std::printf(", %s %.0f", stage, res.stages[stage].value("seconds", 0.0));
  std::printf("; this session %.0f s; wrote %s\n", total, res.model_json.c_str());
}

void registerTrainHlmCommand(CLI::App& train) {
  auto o = std::make_shared<TrainHlmOptions>();
  CLI::App* cmd = train.add_subcommand("hlm", "FeudalNav's high-level manager: clusters, SMoG, isomap, imitator");
  cmd->add_option("--demos", o->demos, "demonstration set (navbench demos generate)")->required();
  cmd->add_option("--scenes", o->scenes, "directory of the homes it was made in (.glb)")->required();
  cmd->add_option("--out", o->out, "model directory")->required();
  cmd->add_option("--preset", o->preset, "quick, cpu or paper")->capture_default_str();
  cmd->add_flag("--baselines", o->baselines, "also train MoCo on the same positives (for viz latent)");
  cmd->add_option("--hold-out-every", o->hold_out_every,
                  "hold every N-th home (by scene id) out of training, for viz latent and viz mpm")
      ->capture_default_str();
  cmd->add_option("--groups", o->groups, "SMoG's K (0 = the preset's)")->capture_default_str();
  cmd->add_option("--smog-epochs", o->smog_epochs, "SMoG epochs (0 = the preset's)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
  cmd->add_option("--threads", o->threads, "torch and matching threads (0 = one per core)")->capture_default_str();
  cmd->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
  cmd->add_flag("--resume", o->resume, "continue: finished stages and epochs are kept");
  cmd->callback([o] { trainHlmModel(*o); });
}

}  // namespace navbench::app
