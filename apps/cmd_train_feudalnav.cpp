// `navbench train feudalnav --demos DIR --scenes DIR --out MODEL_DIR
//  [--preset quick|cpu|paper] [--hlm HLM_DIR] [--waynets agent|all|LIST]
//  [--frame-fraction F] [--episodes N] [--seed S] [--threads K] [--workers W] [--resume]`:
// FeudalNav stage by stage (agents/feudalnav/FeudalNavConfig.h for the
// layout): the high-level manager (trained, or copied from --hlm), the
// WayNets, the Cl worker, the goal thresholds calibrated on train-home
// episodes, and the manifest (written last). Every stage and epoch is kept
// by --resume.
#include "agents/feudalnav/FeudalNavConfig.h"
#include "agents/feudalnav/HlmModel.h"
#include "apps/Commands.h"
#include "apps/GoalCalibration.h"
#include "apps/TorchPlugin.h"
#include "apps/TrainHlm.h"
#include "apps/TrainHomes.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "eval/RunDirectory.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace navbench::app {

namespace {

namespace fs = std::filesystem;

struct TrainFeudalNavOptions {
  std::string demos, scenes, out, preset = "quick", hlm, waynets = "agent";
  double frame_fraction = 0.0;  // 0: the preset's
  int threads = 0, workers = 1, episodes = 0;
  uint64_t seed = 0;
  bool resume = false;
};

/// The (map, input) pairs asked for: "agent" (the full agent's H, RGBD-M),
/// "all" (Table 2's nine), or a comma-separated list of MAP-INPUT names
/// ("H-rgbd-m,none-rgb").
std::vector<std::pair<std::optional<feudalnav::MpmVariant>, feudalnav::WayNetInput>> wayNetsAsked(const std::string& s) {
  std::vector<std::pair<std::optional<feudalnav::MpmVariant>, feudalnav::WayNetInput>> out;
  auto add = [&](std::optional<feudalnav::MpmVariant> map, feudalnav::WayNetInput input) {
    for (const auto& p : out)
      if (p.first == map && p.second == input) return;
    out.emplace_back(map, input);
  };
  if (s == "agent" || s == "all") {
    add(feudalnav::MpmVariant::Heat, feudalnav::WayNetInput::RgbdM);
    if (s == "all")
      for (const auto& row : feudalnav::ablationRows()) add(row.map, row.waynet);
    return out;
  }
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t dash = item.find('-');
    if (dash == std::string::npos) fail("--waynets: '{}' is not MAP-INPUT (e.g. H-rgbd-m, none-rgb)", item);
    const auto map = feudalnav::parseMapChoice(item.substr(0, dash));
    const auto input = feudalnav::parseWayNetInput(item.substr(dash + 1));
    if (feudalnav::wayNetUsesMap(input) != map.has_value())
      fail("--waynets: '{}': -m inputs need a map (H, C, A), the others take none", item);
    add(map, input);
  }
  if (out.empty()) fail("--waynets: no WayNet named");
  return out;
}

/// The HLM files a FeudalNav model needs, copied from a trained HLM directory.
void copyHlm(const fs::path& from, const fs::path& to) {
  if (!fs::exists(from / "model.json")) fail("--hlm '{}' holds no trained HLM (no model.json)", from.string());
  fs::create_directories(to / "smog");
  for (const char* f : {"smog/encoder.pt", "imitator.pt", "features.f32", "clusters.json", "isomap.f32"})
    if (fs::exists(from / f)) fs::copy_file(from / f, to / f, fs::copy_options::overwrite_existing);
  fs::copy_file(from / "model.json", to / "model.json", fs::copy_options::overwrite_existing);  // last: it means done
}

void trainFeudalNav(const TrainFeudalNavOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out(o.out);
  if (fs::exists(out / "model.json") && !o.resume)
    fail("'{}' already holds a trained FeudalNav: pass --resume to continue it, or pick another directory", o.out);
  feudalnav::WayNetPreset wp = feudalnav::wayNetPreset(o.preset);
  if (o.frame_fraction > 0) wp.frame_fraction = o.frame_fraction;
  const feudalnav::WorkerPreset kp = feudalnav::workerPreset(o.preset);
  const auto asked = wayNetsAsked(o.waynets);
  const nlohmann::json provenance = nlohmann::json::parse(eval::processProvenanceJson());

  // Stage 1: the high-level manager.
  const fs::path hlm = out / "hlm";
  if (!fs::exists(hlm / "model.json")) {
    if (!o.hlm.empty()) {
      std::fprintf(stderr, "train feudalnav: hlm: copying %s\n", o.hlm.c_str());
      copyHlm(o.hlm, hlm);
    } else {
      TrainHlmOptions h;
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
  const nlohmann::json hlm_manifest = [&] {
    std::ifstream in(hlm / "model.json");
    return nlohmann::json::parse(in);
  }();
  const std::vector<std::string> held_out = hlm_manifest.at("data").at("held_out_homes").get<std::vector<std::string>>();

  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  std::map<std::string, demos::FrameScene> scenes = loadFrameScenes(o.scenes, trajectories);
  const demos::DemoFrames data(std::move(trajectories), std::move(scenes));

  // Stage 2: the WayNets.
  nlohmann::ordered_json waynets = nlohmann::ordered_json::object();
  for (const auto& [map, input] : asked) {
    feudalnav::WayNetTrainRequest r;
    r.demos_dir = o.demos;
    r.out = (out / feudalnav::wayNetDirName(map, input)).string();
    r.hlm_dir = hlm.string();
    r.preset = wp;
    r.map = map;
    r.input = input;
    if (map == feudalnav::MpmVariant::Clusters)
      r.cluster_of = globalClusterIds(readClusters(hlm / "clusters.json", o.demos, data), data);
    r.held_out_homes = held_out;
    r.seed = o.seed;
    r.resume = o.resume;
    r.threads = o.threads;
    r.render_workers = o.workers;
    r.provenance = provenance;
    std::fprintf(stderr, "train feudalnav: %s ...\n", fs::path(r.out).filename().c_str());
    const feudalnav::WayNetTrainResult res = torchPlugin().trainWayNet(data, r);
    std::printf("%s: held-out pixel error %.1f px at 640x480 (centre click %.1f px)\n",
                fs::path(r.out).filename().c_str(), res.figures.value("pixel_error_640x480", 0.0),
                res.figures.value("centre_click_pixel_error", 0.0));
  }

  // Every WayNet the directory holds (earlier sessions' too), for the manifest.
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string().rfind("waynet-", 0) == 0 && fs::exists(e.path() / "model.json"))
      dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& d : dirs) {
    std::ifstream in(d / "model.json");
    const nlohmann::json f = nlohmann::json::parse(in).value("figures", nlohmann::json::object());
    waynets[d.filename().string()] = {{"pixel_error_640x480", f.value("pixel_error_640x480", 0.0)},
                                      {"centre_click_pixel_error", f.value("centre_click_pixel_error", 0.0)}};
  }

  // Stage 3: the Cl worker.
  feudalnav::WorkerTrainRequest w;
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
  const feudalnav::WorkerTrainResult worker = torchPlugin().trainWorker(data, w);
  std::printf("worker-cl: held-out accuracy %.3f\n", worker.figures.value("held_out_accuracy", 0.0));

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
  nlohmann::ordered_json m;
  m["kind"] = "feudalnav";
  m["format"] = 1;
  m["preset"] = o.preset;
  m["hlm"] = "hlm";
  m["waynets"] = waynets;
  m["worker"] = "worker-cl";
  m["goal"] = feudalnav::goalConfigJson(goal.config);
  m["goal_calibration"] = "goal_calibration.json";
  m["agent_default"] = {{"mpm", "H"}, {"waynet", "rgbd-m"}, {"worker", "cl"}};
  nlohmann::ordered_json deviations;
  auto component = [&](const fs::path& dir) {
    std::ifstream in(dir / "model.json");
    const nlohmann::json c = nlohmann::json::parse(in);
    return c.value("deviations_from_paper", nlohmann::json::object());
  };
  deviations["hlm"] = component(hlm);
  for (const auto& [name, _] : waynets.items()) deviations[name] = component(out / name);
  deviations["worker-cl"] = component(out / "worker-cl");
  deviations["goal"] = "alpha_k, alpha_m and psi calibrated on train-home episodes (ORB confidence, not SuperGlue's "
                       "score; the paper: 0.7, 0.7, 0.85)";
  m["deviations_from_paper"] = deviations;
  const fs::path manifest = fs::path(o.demos) / "manifest.json";
  m["data"] = {{"demos", fs::absolute(o.demos).string()},
               {"manifest_fnv1a64", fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none")},
               {"held_out_homes", held_out}};
  m["git_revision"] = provenance.value("git_revision", std::string("unknown"));
  m["provenance"] = provenance;
  demos::writeFileAtomic((out / "model.json").string(), m.dump(2) + "\n");
  std::printf("feudalnav (%s): this session %.0f s; wrote %s\n", o.preset.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              (out / "model.json").c_str());
}

}  // namespace

void registerTrainFeudalNavCommand(CLI::App& train) {
  auto o = std::make_shared<TrainFeudalNavOptions>();
  CLI::App* cmd = train.add_subcommand("feudalnav", "FeudalNav end to end: HLM, WayNets, Cl worker, goal thresholds");
  cmd->add_option("--demos", o->demos, "demonstration set (navbench demos generate)")->required();
  cmd->add_option("--scenes", o->scenes, "directory of the train homes it was made in (.glb)")->required();
  cmd->add_option("--out", o->out, "model directory")->required();
  cmd->add_option("--preset", o->preset, "quick, cpu or paper")->capture_default_str();
  cmd->add_option("--hlm", o->hlm, "a trained HLM directory to copy instead of training one (navbench train hlm)");
  cmd->add_option("--waynets", o->waynets,
                  "agent (H, RGBD-M), all (Table 2's nine) or a list like H-3rgbd-m,none-rgb")
      ->capture_default_str();
  cmd->add_option("--frame-fraction", o->frame_fraction,
                  "WayNet: fraction of the training decisions per epoch (0 = the preset's)")
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "goal calibration: train-home episodes (0 = the preset's)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
  cmd->add_option("--threads", o->threads, "torch threads (0 = one per core)")->capture_default_str();
  cmd->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
  cmd->add_flag("--resume", o->resume, "continue: finished stages and epochs are kept");
  cmd->callback([o] { trainFeudalNav(*o); });
}

}  // namespace navbench::app
