// What the NRNS baseline brings to the torch plugin (PluginRegistry.h): the
// agents `nrns` and `nrns+navmesh` and `train nrns` on a shortest-path set.
#include "agents/nrns/train/NrnsPlugin.h"

#include "agents/PluginCli.h"
#include "agents/nrns/NrnsConfig.h"
#include "core/Error.h"
#include "demos/FrameLoader.h"
#include "demos/TrainHomes.h"

#include <cstdio>
#include <memory>

namespace navbench::nrns {

namespace {

constexpr const char* kDefaultModel = NAVBENCH_SOURCE_DIR "/models/nrns-cpu/model.json";

struct TrainNrnsOptions {
  std::string demos, scenes, out, preset = "quick", pairs;
  std::string encoder = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/hlm";
  int epochs = 0, threads = 0, workers = 1;
  float pose_noise_std = 0.0f;
  uint64_t seed = 0;
  bool resume = false;
};

void trainNrnsModel(const TrainNrnsOptions& o, const std::string& provenance) {
  NrnsTrainRequest r;
  r.preset = nrnsPreset(o.preset);
  if (o.epochs < 0) fail("--epochs must be positive, got {}", o.epochs);
  if (o.epochs > 0) r.preset.epochs = o.epochs;
  if (!o.pairs.empty()) {
    if (o.pairs != "goal" && o.pairs != "walk") fail("--pairs must be goal or walk, got '{}'", o.pairs);
    r.preset.pairs = o.pairs;
  }
  r.demos_dir = o.demos;
  r.scenes = o.scenes;
  r.encoder = o.encoder;
  r.out = o.out;
  r.seed = o.seed;
  r.pose_noise_std_m = o.pose_noise_std;
  r.resume = o.resume;
  r.threads = o.threads;
  r.render_workers = o.workers;
  r.provenance = nlohmann::json::parse(provenance);
  const demos::DemoFrames data = demos::trainingFrames(demos::DemoFrames::readSet(o.demos), o.scenes);
  const NrnsTrainResult res = trainNrns(data, r);
  std::printf("nrns (%s): held-out homes %s; %.1f s this session; wrote %s\n", r.preset.name.c_str(),
              res.held_out.dump().c_str(), res.seconds, res.model_json.c_str());
}

}  // namespace

void registerNrnsPlugin(agents::PluginRegistry& r) {
  for (const GhostValidity v : {GhostValidity::Depth, GhostValidity::Navmesh})
    r.agents.add(describeNrnsAgent(v, &loadNrnsModel, kDefaultModel));
  const auto provenance = r.provenance_json;
  r.commands.push_back(agents::cliCommand(
      "train", "nrns", "NRNS's distance GCN, switch and goal heads on shortest-path walks (frozen FeudalNav encoder)",
      [provenance](CLI::App& app) {
        auto o = std::make_shared<TrainNrnsOptions>();
        CLI::App* cmd = &app;
        cmd->add_option("--demos", o->demos, "shortest-path set (navbench demos generate --kind shortest-path)")
            ->required();
        cmd->add_option("--scenes", o->scenes, "directory of the homes it was made in (.glb)")->required();
        cmd->add_option("--out", o->out, "model directory (model.json, nets.pt, checkpoints/)")->required();
        cmd->add_option("--encoder", o->encoder, "HLM directory whose SMoG encoder is frozen")->capture_default_str();
        cmd->add_option("--preset", o->preset, "quick, cpu or paper")->capture_default_str();
        cmd->add_option("--epochs", o->epochs, "total epochs (0 = the preset's)")->capture_default_str();
        cmd->add_option("--pose-noise-std", o->pose_noise_std,
                        "odometry noise of the walks' graphs, meters a step (NRNS's sensor; the w/ noise model)")
            ->capture_default_str();
        cmd->add_option("--pairs", o->pairs,
                        "the heads' view-goal pairs: goal (the walk's goal; the preset's) or walk (also later views)");
        cmd->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
        cmd->add_option("--threads", o->threads, "torch intra-op threads (0 = one per core)")->capture_default_str();
        cmd->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
        cmd->add_flag("--resume", o->resume, "continue from the newest checkpoint in --out");
        cmd->callback([o, provenance] { trainNrnsModel(*o, provenance()); });
      }));
}

}  // namespace navbench::nrns
