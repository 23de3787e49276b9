// `navbench train bc_gru|bc_metric_map --demos DIR --scenes DIR --out
//  MODEL_DIR [--encoder HLM_DIR] [--preset quick|cpu|paper] [--epochs N]
//  [--seed S] [--threads K] [--workers K] [--resume]`: the behaviour-cloning
// baselines (agents/bc/BcConfig.h) on a shortest-path demonstration set.
// Torch runs in the plugin (apps/TorchPlugin.h).
#include "agents/bc/BcConfig.h"
#include "apps/Commands.h"
#include "apps/TorchPlugin.h"
#include "apps/TrainHomes.h"
#include "core/Error.h"
#include "eval/RunDirectory.h"

#include <cmath>
#include <cstdio>
#include <memory>

namespace navbench::app {

namespace {

struct TrainBcOptions {
  std::string demos, scenes, out, preset = "quick";
  std::string encoder = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/hlm";
  int epochs = 0, threads = 0, workers = 1;
  uint64_t seed = 0;
  bool resume = false;
};

void trainBc(bc::BcKind kind, const TrainBcOptions& o) {
  bc::BcTrainRequest r;
  r.kind = kind;
  r.preset = bc::bcPreset(o.preset, kind);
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
  r.provenance = nlohmann::json::parse(eval::processProvenanceJson());
  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  const size_t cap = static_cast<size_t>(r.preset.max_trajectories);
  if (cap > 0 && trajectories.size() > cap) {
    // An even stride over the set, which is ordered by split: every split keeps its share.
    std::vector<demos::Trajectory> kept;
    for (size_t k = 0; k < cap; ++k) kept.push_back(std::move(trajectories[k * trajectories.size() / cap]));
    std::fprintf(stderr, "navbench: train %s: %zu of the set's %zu trajectories (preset %s)\n", bc::bcKindName(kind),
                 kept.size(), trajectories.size(), r.preset.name.c_str());
    trajectories = std::move(kept);
  }
  std::map<std::string, demos::FrameScene> scenes = loadFrameScenes(o.scenes, trajectories);
  const demos::DemoFrames data(std::move(trajectories), std::move(scenes));
  const bc::BcTrainResult res = torchPlugin().trainBc(data, r);
  std::printf("%s (%s): step accuracy %.1f%% on training episodes", bc::bcKindName(kind), r.preset.name.c_str(),
              100.0 * res.train_accuracy);
  if (!std::isnan(res.held_out_accuracy)) std::printf(", %.1f%% on held-out homes", 100.0 * res.held_out_accuracy);
  std::printf("; %.1f s this session; wrote %s\n", res.seconds, res.model_json.c_str());
}

}  // namespace

void registerTrainBcCommand(CLI::App& train) {
  for (const bc::BcKind kind : {bc::BcKind::Gru, bc::BcKind::MetricMap}) {
    auto o = std::make_shared<TrainBcOptions>();
    CLI::App* cmd = train.add_subcommand(
        bc::bcKindName(kind), kind == bc::BcKind::Gru
                                  ? "BC ResNet+GRU on shortest-path demonstrations (frozen FeudalNav encoder)"
                                  : "BC ResNet+Metric Map on shortest-path demonstrations (map from depth and pose)");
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
    cmd->callback([kind, o] { trainBc(kind, *o); });
  }
}

}  // namespace navbench::app
