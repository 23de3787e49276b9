// FeudalNav's training pipelines (FeudalNavPipeline.h).
#include "agents/feudalnav/train/FeudalNavPipeline.h"

#include "agents/feudalnav/FeudalNavConfig.h"
#include "agents/feudalnav/FeudalNavManifest.h"
#include "agents/feudalnav/HlmManifest.h"
#include "agents/feudalnav/HlmModel.h"
#include "agents/feudalnav/WayNetManifest.h"
#include "agents/feudalnav/train/ClickTraining.h"
#include "agents/feudalnav/train/ClusterDemos.h"
#include "agents/feudalnav/train/FeudalNavTraining.h"
#include "agents/feudalnav/train/GoalCalibration.h"
#include "agents/feudalnav/train/HlmTraining.h"
#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "demos/FrameLoader.h"
#include "demos/TrainHomes.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

namespace navbench::feudalnav {

namespace fs = std::filesystem;

void trainHlmModel(const TrainHlmOptions& o) {
  HlmTrainRequest r;
  r.preset = hlmPreset(o.preset);
  if (o.groups < 0 || o.smog_epochs < 0) fail("--groups and --smog-epochs must be positive (0 = the preset's)");
  if (o.groups > 0) r.preset.groups = o.groups;
  if (o.smog_epochs > 0) r.preset.smog_epochs = o.smog_epochs;
  if (o.isomap_neighbours < 0) fail("--isomap-neighbours must be positive (0 = the preset's)");
  if (o.isomap_neighbours > 0) r.preset.isomap_neighbours = o.isomap_neighbours;
  r.preset.instance_weight = o.instance_weight;
  r.preset.temporal_window = o.temporal_window;
  checkHlmLevers(r.preset);
  if (o.hold_out_every < 2) fail("--hold-out-every must be at least 2, got {}", o.hold_out_every);
  r.demos_dir = o.demos;
  r.out = o.out;
  r.seed = o.seed;
  r.resume = o.resume;
  r.baselines = o.baselines;
  r.threads = o.threads;
  r.render_workers = o.workers;
  r.provenance = o.provenance;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  r.held_out_homes = demos::heldOutHomes(trajectories, o.hold_out_every);
  const demos::DemoFrames data = demos::trainingFrames(std::move(trajectories), o.scenes);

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
    co.provenance = o.provenance;
    const auto tc = std::chrono::steady_clock::now();
    clusterDemos(co);
    cluster_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
  } else {
    std::fprintf(stderr, "train hlm: clusters: using %s\n", clusters_path.c_str());
  }
  const ClustersFile clusters = readClustersFile(clusters_path.string(), o.demos, data);
  r.cluster_of = globalClusterIds(clusters, data);
  r.clusters_summary = clusters.summary;
  r.clusters_summary["seconds"] = cluster_seconds > 0 ? cluster_seconds : clusters.seconds;

  const HlmTrainResult res = trainHlm(data, r);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("hlm (%s): clusters %.1f per 315 frames at purity %.3f; imitator R^2 %.3f on held-out frames; ",
              r.preset.name.c_str(), clusters.summary.value("clusters_per_315_frames", 0.0), clusters.summary.value("purity", 0.0),
              res.imitator_r2);
  std::printf("stage seconds: clusters %.0f", r.clusters_summary["seconds"].get<double>());
  for (const char* stage : {"smog", "moco", "features", "isomap", "imitator", "mpm_calibration"})
    if (res.stages.contains(stage)) std::printf(", %s %.0f", stage, res.stages[stage].value("seconds", 0.0));
  std::printf("; this session %.0f s; wrote %s\n", total, res.model_json.c_str());
}


namespace {

/// The (map, input) pairs asked for: "agent" (the full agent's H, RGBD-M),
/// "all" (Table 2's nine), or a comma-separated list of MAP-INPUT names
/// ("H-rgbd-m,none-rgb").
std::vector<std::pair<std::optional<MpmVariant>, WayNetInput>> wayNetsAsked(const std::string& s) {
  std::vector<std::pair<std::optional<MpmVariant>, WayNetInput>> out;
  auto add = [&](std::optional<MpmVariant> map, WayNetInput input) {
    for (const auto& p : out)
      if (p.first == map && p.second == input) return;
    out.emplace_back(map, input);
  };
  if (s == "agent" || s == "all") {
    add(MpmVariant::Heat, WayNetInput::RgbdM);
    if (s == "all")
      for (const auto& row : ablationRows()) add(row.map, row.waynet);
    return out;
  }
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t dash = item.find('-');
    if (dash == std::string::npos) fail("--waynets: '{}' is not MAP-INPUT (e.g. H-rgbd-m, none-rgb)", item);
    const auto map = parseMapChoice(item.substr(0, dash));
    const auto input = parseWayNetInput(item.substr(dash + 1));
    if (wayNetUsesMap(input) != map.has_value())
      fail("--waynets: '{}': -m inputs need a map (H, C, A), the others take none", item);
    add(map, input);
  }
  if (out.empty()) fail("--waynets: no WayNet named");
  return out;
}

/// The HLM files a FeudalNav model needs, copied from a trained HLM directory.
/// A held-out figure of a WayNet's figures: NaN where it is null (no held-out homes) or absent.
double heldOutFigure(const nlohmann::json& figures, const char* key) {
  const auto it = figures.find(key);
  return it != figures.end() && it->is_number() ? it->get<double>() : std::nan("");
}

void copyHlm(const fs::path& from, const fs::path& to) {
  if (!fs::exists(from / "model.json")) fail("--hlm '{}' holds no trained HLM (no model.json)", from.string());
  fs::create_directories(to / "smog");
  for (const char* f : {"smog/encoder.pt", "smog/model.json", "imitator.pt", "features.f32", "clusters.json", "isomap.f32"})
    if (fs::exists(from / f)) fs::copy_file(from / f, to / f, fs::copy_options::overwrite_existing);
  fs::copy_file(from / "model.json", to / "model.json", fs::copy_options::overwrite_existing);  // last: it means done
}

}  // namespace

void trainFeudalNavModel(const TrainFeudalNavOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out(o.out);
  if (fs::exists(out / "model.json") && !o.resume)
    fail("'{}' already holds a trained FeudalNav: pass --resume to continue it, or pick another directory", o.out);
  WayNetPreset wp = wayNetPreset(o.preset);
  if (o.frame_fraction > 0) wp.frame_fraction = o.frame_fraction;
  if (!o.waynet_head.empty()) wp.head = o.waynet_head;
  checkWayNetPreset(wp);
  const WorkerPreset kp = workerPreset(o.preset);
  const auto asked = wayNetsAsked(o.waynets);
  const nlohmann::json provenance = o.provenance;

  // Stage 1: the high-level manager.
  const fs::path hlm = out / "hlm";
  if (!fs::exists(hlm / "model.json")) {
    if (!o.hlm.empty()) {
      std::fprintf(stderr, "train feudalnav: hlm: copying %s\n", o.hlm.c_str());
      copyHlm(o.hlm, hlm);
    } else {
      TrainHlmOptions h;
      h.provenance = o.provenance;
      h.demos = o.demos;
      h.scenes = o.scenes;
      h.out = hlm.string();
      h.preset = o.preset;
      h.threads = o.threads;
      h.workers = o.workers;
      h.seed = o.seed;
      h.resume = true;  // its own stages resume inside
      trainHlmModel(h);
    }
  }
  const HlmManifest hlm_manifest = readHlmManifest((hlm / "model.json").string());
  const std::vector<std::string> held_out = hlm_manifest.held_out_homes;

  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  const demos::DemoFrames data = demos::trainingFrames(std::move(trajectories), o.scenes);

  // Stage 2: the WayNets.
  nlohmann::ordered_json waynets = nlohmann::ordered_json::object();
  for (const auto& [map, input] : asked) {
    WayNetTrainRequest r;
    r.demos_dir = o.demos;
    r.out = (out / wayNetDirName(map, input)).string();
    r.hlm_dir = hlm.string();
    r.preset = wp;
    r.map = map;
    r.input = input;
    if (map == MpmVariant::Clusters)
      r.cluster_of = globalClusterIds(readClustersFile((hlm / "clusters.json").string(), o.demos, data), data);
    r.held_out_homes = held_out;
    r.seed = o.seed;
    r.resume = o.resume;
    r.threads = o.threads;
    r.render_workers = o.workers;
    r.provenance = provenance;
    std::fprintf(stderr, "train feudalnav: %s ...\n", fs::path(r.out).filename().c_str());
    const WayNetTrainResult res = trainWayNet(data, r);
    std::printf("%s: held-out pixel error %.1f px at 640x480 (centre click %.1f px)\n",
                fs::path(r.out).filename().c_str(), heldOutFigure(res.figures, "pixel_error_640x480"),
                heldOutFigure(res.figures, "centre_click_pixel_error"));
  }

  // Every WayNet the directory holds (earlier sessions' too), for the manifest.
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string().rfind("waynet-", 0) == 0 && fs::exists(e.path() / "model.json"))
      dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& d : dirs) {
    const nlohmann::json f = nlohmann::json::parse(readWayNetManifest((d / "model.json").string()).figures);
    const auto figure = [&](const char* key) {  // null without held-out homes, as written
      const double v = heldOutFigure(f, key);
      return std::isnan(v) ? nlohmann::json() : nlohmann::json(v);
    };
    waynets[d.filename().string()] = {{"pixel_error_640x480", figure("pixel_error_640x480")},
                                      {"centre_click_pixel_error", figure("centre_click_pixel_error")}};
  }

  // Stage 3: the Cl worker.
  WorkerTrainRequest w;
  w.demos_dir = o.demos;
  w.out = (out / "worker-cl").string();
  w.preset = kp;
  w.frame_width = wp.width;
  w.frame_height = wp.height;
  w.held_out_homes = held_out;
  w.seed = o.seed;
  w.resume = o.resume;
  w.threads = o.threads;
  w.render_workers = o.workers;
  w.provenance = provenance;
  std::fprintf(stderr, "train feudalnav: worker-cl ...\n");
  const WorkerTrainResult worker = trainWorker(data, w);
  std::printf("worker-cl: held-out accuracy %.3f\n", heldOutFigure(worker.figures, "held_out_accuracy"));

  // Stage 4: the goal thresholds, on episodes in the train homes.
  GoalCalibrationRequest g;
  g.scenes = o.scenes;
  g.hlm_dir = hlm.string();
  g.out = (out / "goal_calibration.json").string();
  g.episodes = o.episodes > 0 ? o.episodes : (o.preset == "quick" ? 4 : 60);
  g.seed = o.seed;
  g.threads = o.threads;
  g.resume = o.resume;
  const GoalCalibration goal = calibrateGoal(g);
  std::printf("goal: alpha_k %.3f, alpha_m %.3f, psi %.2f, gate %.3f (%s)\n", goal.config.alpha_k,
              goal.config.alpha_m, goal.config.psi, goal.config.gate, g.out.c_str());

  // The manifest, last.
  FeudalNavManifest m;
  m.preset = o.preset;
  m.waynets = waynets;
  m.goal = goal.config;
  auto deviations = [](const std::string& text) { return nlohmann::json::parse(text); };
  m.deviations_from_paper["hlm"] = deviations(hlm_manifest.deviations_from_paper);
  for (const auto& [name, _] : waynets.items())
    m.deviations_from_paper[name] = deviations(readWayNetManifest((out / name / "model.json").string()).deviations_from_paper);
  m.deviations_from_paper["worker-cl"] =
      deviations(readWorkerManifest((out / "worker-cl" / "model.json").string()).deviations_from_paper);
  m.deviations_from_paper["goal"] =
      "alpha_k, alpha_m and psi calibrated on train-home episodes (ORB confidence, not SuperGlue's score; the "
      "paper: 0.7, 0.7, 0.85)";
  const fs::path manifest = fs::path(o.demos) / "manifest.json";
  m.demos = fs::path(o.demos).filename().string();
  m.demos_manifest_fnv1a64 = fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none");
  m.held_out_homes = held_out;
  m.git_revision = o.provenance.value("git_revision", std::string("unknown"));
  m.provenance = o.provenance;
  writeFeudalNavManifest((out / "model.json").string(), m);
  std::printf("feudalnav (%s): this session %.0f s; wrote %s\n", o.preset.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              (out / "model.json").c_str());
}


void trainClickNetModel(const TrainClickNetOptions& o) {
  ClickTrainRequest r;
  r.preset = clickNetPreset(o.preset);
  if (o.epochs < 0) fail("--epochs must be positive, got {}", o.epochs);
  if (o.epochs > 0) r.preset.epochs = o.epochs;
  r.demos_dir = o.demos;
  r.out = o.out;
  r.seed = o.seed;
  r.resume = o.resume;
  r.threads = o.threads;
  r.render_workers = o.workers;
  r.provenance = o.provenance;
  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  const demos::DemoFrames data = demos::trainingFrames(std::move(trajectories), o.scenes);
  const ClickTrainResult res = trainClickNet(data, r, {});
  const double final_loss = res.losses.empty() ? 0.0 : res.losses.back();
  std::printf("click net (%s): %zu epochs in %.1f s; loss %.5f vs %.5f for the mean click (%.0f%%)",
              r.preset.name.c_str(), res.losses.size(), res.wall_seconds, final_loss, res.baseline,
              res.baseline > 0 ? 100.0 * final_loss / res.baseline : 0.0);
  if (!res.held_out_losses.empty())
    std::printf("; held out %.5f vs %.5f (%.0f%%)", res.held_out_losses.back(), res.held_out_baseline,
                res.held_out_baseline > 0 ? 100.0 * res.held_out_losses.back() / res.held_out_baseline : 0.0);
  std::printf("; wrote %s\n", res.model_json.c_str());
}


}  // namespace navbench::feudalnav
