// `navbench train clicknet --demos DIR --scenes DIR --out MODEL_DIR
//  [--preset quick|cpu|paper] [--epochs N] [--seed S] [--threads K]
//  [--resume]`: trains the click network on a demonstration set
// (learn/ClickTraining.h), re-rendering its frames from the homes it was
// made in. Torch runs in the plugin (apps/TorchPlugin.h).
#include "apps/Commands.h"
#include "apps/TrainHomes.h"
#include "core/Error.h"
#include "eval/RunDirectory.h"
#include "apps/TorchPlugin.h"

#include <cstdio>
#include <memory>

namespace navbench::app {

namespace {

struct TrainOptions {
  std::string demos, scenes, out, preset = "quick";
  int epochs = 0, threads = 0, workers = 1;
  uint64_t seed = 0;
  bool resume = false;
};

void trainClickNet(const TrainOptions& o) {
  learn::ClickTrainRequest r;
  r.preset = learn::clickNetPreset(o.preset);
  if (o.epochs < 0) fail("--epochs must be positive, got {}", o.epochs);
  if (o.epochs > 0) r.preset.epochs = o.epochs;
  r.demos_dir = o.demos;
  r.out = o.out;
  r.seed = o.seed;
  r.resume = o.resume;
  r.threads = o.threads;
  r.render_workers = o.workers;
  r.provenance = nlohmann::json::parse(eval::processProvenanceJson());
  std::vector<demos::Trajectory> trajectories = demos::DemoFrames::readSet(o.demos);
  std::map<std::string, demos::FrameScene> scenes = loadFrameScenes(o.scenes, trajectories);
  const demos::DemoFrames data(std::move(trajectories), std::move(scenes));
  const learn::ClickTrainResult res = torchPlugin().trainClickNet(data, r, {});
  const double final_loss = res.losses.empty() ? 0.0 : res.losses.back();
  std::printf("click net (%s): %zu epochs in %.1f s; loss %.5f vs %.5f for the mean click (%.0f%%)",
              r.preset.name.c_str(), res.losses.size(), res.wall_seconds, final_loss, res.baseline,
              res.baseline > 0 ? 100.0 * final_loss / res.baseline : 0.0);
  if (!res.held_out_losses.empty())
    std::printf("; held out %.5f vs %.5f (%.0f%%)", res.held_out_losses.back(), res.held_out_baseline,
                res.held_out_baseline > 0 ? 100.0 * res.held_out_losses.back() / res.held_out_baseline : 0.0);
  std::printf("; wrote %s\n", res.model_json.c_str());
}

}  // namespace

void registerTrainCommand(CLI::App& app) {
  CLI::App* train = app.add_subcommand("train", "train networks on demonstration sets");
  train->require_subcommand(1);
  auto o = std::make_shared<TrainOptions>();
  CLI::App* click = train->add_subcommand("clicknet", "predict the expert's click from the RGB-D frame");
  click->add_option("--demos", o->demos, "demonstration set (navbench demos generate)")->required();
  click->add_option("--scenes", o->scenes, "directory of the homes it was made in (.glb)")->required();
  click->add_option("--out", o->out, "model directory (model.json, model.pt, checkpoints/)")->required();
  click->add_option("--preset", o->preset, "quick, cpu or paper")->capture_default_str();
  click->add_option("--epochs", o->epochs, "total epochs (0 = the preset's)")->capture_default_str();
  click->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
  click->add_option("--threads", o->threads, "torch intra-op threads (0 = one per core)")->capture_default_str();
  click->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
  click->add_flag("--resume", o->resume, "continue from the newest checkpoint in --out");
  click->callback([o] { trainClickNet(*o); });
  registerTrainHlmCommand(*train);
  registerTrainFeudalNavCommand(*train);
  registerTrainBcCommand(*train);
}

}  // namespace navbench::app
