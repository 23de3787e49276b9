// What the behaviour-cloning baselines bring to the torch plugin
// (PluginRegistry.h): the agents `bc_gru` and `bc_metric_map` and their
// `train` commands, on shortest-path demonstration sets.
#include "agents/bc/train/BcPlugin.h"

#include "agents/PluginCli.h"
#include "agents/bc/BcConfig.h"
#include "core/Error.h"
#include "demos/FrameLoader.h"
#include "demos/TrainHomes.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

namespace navbench::bc {

namespace {

struct TrainBcOptions {
  std::string demos, scenes, out, preset = "quick";
  std::string encoder = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/hlm";
  int epochs = 0, threads = 0, workers = 1;
  uint64_t seed = 0;
  bool resume = false;
  nlohmann::json provenance = nlohmann::json::object();
};

void trainBcModel(BcKind kind, const TrainBcOptions& o) {
  BcTrainRequest r;
  r.kind = kind;
  r.preset = bcPreset(o.preset, kind);
  if (o.epochs < 0) fail("--epochs must be positive, got {}", o.epochs);
  if (o.epochs > 0) r.preset.epochs = o.epochs;
  r.demos_dir = o.demos;
  r.scenes = o.scenes;
  r.encoder = o.encoder;
  r.out = o.out;
  r.seed = o.seed;
  r.resume = o.resume;
  r.threads = o.threads;
  r.render_workers = o.workers;
  r.provenance = o.provenance;
  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  const size_t cap = static_cast<size_t>(r.preset.max_trajectories);
  if (cap > 0 && trajectories.size() > cap) {
    // An even stride over the set, which is ordered by split: every split keeps its share.
    std::vector<demos::Trajectory> kept;
    for (size_t k = 0; k < cap; ++k) kept.push_back(std::move(trajectories[k * trajectories.size() / cap]));
    std::fprintf(stderr, "navbench: train %s: %zu of the set's %zu trajectories (preset %s)\n", bcKindName(kind),
                 kept.size(), trajectories.size(), r.preset.name.c_str());
    trajectories = std::move(kept);
  }
  const demos::DemoFrames data = demos::trainingFrames(std::move(trajectories), o.scenes);
  const BcTrainResult res = trainBc(data, r);
  std::printf("%s (%s): step accuracy %.1f%% on training episodes", bcKindName(kind), r.preset.name.c_str(),
              100.0 * res.train_accuracy);
  if (!std::isnan(res.held_out_accuracy)) std::printf(", %.1f%% on held-out homes", 100.0 * res.held_out_accuracy);
  std::printf("; %.1f s this session; wrote %s\n", res.seconds, res.model_json.c_str());
}

}  // namespace

void registerBcPlugin(agents::PluginRegistry& r) {
  const auto provenance = r.provenance_json;
  for (const BcKind kind : {BcKind::Gru, BcKind::MetricMap}) {
    r.agents.add(describeBcAgent(kind, &loadBcModel,
                                 std::string(NAVBENCH_SOURCE_DIR "/models/") + bcKindName(kind) + "-cpu/model.json"));
    const char* summary = kind == BcKind::Gru
                              ? "BC ResNet+GRU on shortest-path demonstrations (frozen FeudalNav encoder)"
                              : "BC ResNet+Metric Map on shortest-path demonstrations (map from depth and pose)";
    r.commands.push_back(agents::cliCommand("train", bcKindName(kind), summary, [kind, provenance](CLI::App& app) {
      auto o = std::make_shared<TrainBcOptions>();
      CLI::App* cmd = &app;
      cmd->add_option("--demos", o->demos, "shortest-path set (navbench demos generate --kind shortest-path)")->required();
      cmd->add_option("--scenes", o->scenes, "directory of the homes it was made in (.glb)")->required();
      cmd->add_option("--out", o->out, "model directory (model.json, net.pt, checkpoints/)")->required();
      cmd->add_option("--encoder", o->encoder, "HLM directory whose SMoG encoder is frozen")->capture_default_str();
      cmd->add_option("--preset", o->preset, "quick, cpu or paper")->capture_default_str();
      cmd->add_option("--epochs", o->epochs, "total epochs (0 = the preset's)")->capture_default_str();
      cmd->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
      cmd->add_option("--threads", o->threads, "torch intra-op threads (0 = one per core)")->capture_default_str();
      cmd->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
      cmd->add_flag("--resume", o->resume, "continue from the newest checkpoint in --out");
      cmd->callback([kind, o, provenance] {
        o->provenance = nlohmann::json::parse(provenance());
        trainBcModel(kind, *o);
      });
    }));
  }
}

}  // namespace navbench::bc
