// What the DD-PPO baseline brings to the torch plugin (PluginRegistry.h): the
// agent `ddppo`, `train ddppo`, `bench ddppo` (training speed and where its
// time goes) and `viz curve` (the learning curve as a picture).
#include "agents/ddppo/train/DdppoPlugin.h"

#include "agents/PluginCli.h"
#include "agents/ddppo/DdppoConfig.h"
#include "agents/ddppo/train/CurveFigure.h"
#include "agents/ddppo/train/DdppoTrain.h"
#include "core/Error.h"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace navbench::ddppo {

namespace {

constexpr const char* kDefaultModel = NAVBENCH_SOURCE_DIR "/models/ddppo-cpu/model.json";

struct TrainOptions {
  std::string episodes, scenes, val, out, preset = "quick";
  long long steps = 0, eval_every = 0, checkpoint_every = 0;
  int val_limit = 10, threads = 1, torch_threads = 1, envs = 0, size = 0, per_scene = 0, rollout = 0;
  uint64_t seed = 0;
  bool resume = false, json = false;
};

DdppoTrainRequest request(const TrainOptions& o) {
  DdppoTrainRequest r;
  r.preset = ddppoPreset(o.preset);
  if (o.steps < 0 || o.eval_every < 0 || o.checkpoint_every < 0 || o.envs < 0 || o.size < 0)
    fail("--steps, --eval-every, --checkpoint-every, --envs and --size must be positive (got {}, {}, {}, {}, {})",
         o.steps, o.eval_every, o.checkpoint_every, o.envs, o.size);
  if (o.steps > 0) r.preset.steps = o.steps;
  if (o.eval_every > 0) r.preset.eval_every = o.eval_every;
  if (o.checkpoint_every > 0) r.preset.checkpoint_every = o.checkpoint_every;
  if (o.envs > 0) r.preset.num_envs = o.envs;
  if (o.rollout < 0) fail("--rollout must be positive, got {}", o.rollout);
  if (o.rollout > 0) r.preset.rollout = o.rollout;
  if (o.size > 0) r.preset.shape.size = o.size;
  if (o.per_scene < 0) fail("--episodes-per-scene must be positive, got {}", o.per_scene);
  if (o.per_scene > 0) r.preset.episodes_per_scene = o.per_scene;
  r.episodes_dir = o.episodes;
  r.scenes = o.scenes;
  r.val_episodes = o.val;
  r.val_limit = o.val_limit;
  r.out = o.out;
  r.seed = o.seed;
  r.resume = o.resume;
  r.threads = o.threads;
  r.torch_threads = o.torch_threads;
  return r;
}

void addCommon(CLI::App& app, TrainOptions& o) {
  app.add_option("--episodes", o.episodes, "episodes made in train homes (navbench episodes generate)")->required();
  app.add_option("--scenes", o.scenes, "directory of their homes (.glb)")->required();
  app.add_option("--preset", o.preset, "quick, cpu or paper")->capture_default_str();
  app.add_option("--steps", o.steps, "total environment steps (0 = the preset's)")->capture_default_str();
  app.add_option("--envs", o.envs, "simulators in lockstep (0 = the preset's)")->capture_default_str();
  app.add_option("--rollout", o.rollout, "steps per env per update (0 = the preset's)")->capture_default_str();
  app.add_option("--size", o.size, "frame size in pixels, a multiple of 16 (0 = the preset's)")->capture_default_str();
  app.add_option("--threads", o.threads, "env worker threads (results do not depend on it)")->capture_default_str();
  app.add_option("--episodes-per-scene", o.per_scene,
                 "episodes an env runs in one home before it draws another (0 = the preset's)");
  app.add_option("--torch-threads", o.torch_threads, "torch intra-op threads (0 = one per core; one is fastest on 2 cores)")->capture_default_str();
  app.add_option("--seed", o.seed, "initialisation, episode and action seed")->capture_default_str();
}

void printTiming(const DdppoTrainResult& res, const DdppoTrainRequest& r, bool json) {
  const DdppoTiming& t = res.timing;
  const double busy = std::max(1e-9, t.total - t.scene_load - t.evaluation);
  const double steps = static_cast<double>(res.steps_this_session);
  const double sim = t.simulation - t.scene_load;
  if (json) {
    std::printf("{\"steps\": %lld, \"size\": %d, \"num_envs\": %d, \"rollout\": %d, \"threads\": %d, "
                "\"steps_per_s\": %.1f, \"seconds\": %.2f, \"scene_load_seconds\": %.2f, "
                "\"share\": {\"simulation\": %.3f, \"inference\": %.3f, \"update\": %.3f}, "
                "\"ms_per_step\": {\"simulation\": %.4f, \"inference\": %.4f, \"update\": %.4f, "
                "\"update_encode\": %.4f, \"update_recurrent\": %.4f, \"update_backward\": %.4f}}\n",
                res.steps_this_session, r.preset.shape.size, r.preset.num_envs, r.preset.rollout, r.threads,
                steps / busy, busy, t.scene_load, sim / busy, t.inference / busy, t.update / busy,
                1e3 * sim / steps, 1e3 * t.inference / steps, 1e3 * t.update / steps, 1e3 * t.update_encode / steps,
                1e3 * t.update_recurrent / steps, 1e3 * t.update_backward / steps);
  } else {
    std::printf("ddppo: %lld steps in %.1f s (%.0f steps/s; scenes loaded in %.1f s more): simulation %.0f%%, "
                "inference %.0f%%, update %.0f%%\n",
                res.steps_this_session, busy, steps / busy, t.scene_load, 100 * sim / busy, 100 * t.inference / busy,
                100 * t.update / busy);
  }
}

}  // namespace

void registerDdppoPlugin(agents::PluginRegistry& r) {
  r.agents.add(describeDdppoAgent(&loadDdppoModel, kDefaultModel));
  const auto provenance = r.provenance_json;
  r.commands.push_back(agents::cliCommand(
      "train", "ddppo", "DD-PPO: a CNN + GRU policy trained with PPO over batched simulators in train homes",
      [provenance](CLI::App& app) {
        auto o = std::make_shared<TrainOptions>();
        addCommon(app, *o);
        app.add_option("--val-episodes", o->val, "validation episodes in train homes (the learning curve)");
        app.add_option("--val-limit", o->val_limit, "validation episodes per split (0 = all)")->capture_default_str();
        app.add_option("--out", o->out, "model directory (model.json, policy.pt, curve.csv, checkpoints/)")->required();
        app.add_option("--eval-every", o->eval_every, "steps between curve points (0 = the preset's)");
        app.add_option("--checkpoint-every", o->checkpoint_every, "steps between checkpoints (0 = the preset's)");
        app.add_flag("--resume", o->resume, "continue from the newest checkpoint in --out");
        app.callback([o, provenance] {
          DdppoTrainRequest q = request(*o);
          q.provenance = nlohmann::json::parse(provenance());
          const DdppoTrainResult res = trainDdppo(q);
          printTiming(res, q, false);
          std::printf("ddppo (%s): %lld steps, %lld episodes, last-100 success %.1f%%; wrote %s\n",
                      q.preset.name.c_str(), res.steps, res.episodes, 100 * res.success, res.model_json.c_str());
        });
      }));
  r.commands.push_back(agents::cliCommand(
      "bench", "ddppo", "DD-PPO training speed: environment steps/s, rollout and update together, and their shares",
      [](CLI::App& app) {
        auto o = std::make_shared<TrainOptions>();
        o->preset = "cpu";
        o->threads = 2;
        addCommon(app, *o);
        app.add_flag("--json", o->json, "print a machine-readable line");
        app.callback([o] {
          DdppoTrainRequest q = request(*o);
          if (o->steps == 0) q.preset.steps = 8LL * q.preset.num_envs * q.preset.rollout;  // 8 updates
          q.out = "(bench)";
          q.write = false;
          printTiming(trainDdppo(q), q, o->json);
        });
      }));
  r.commands.push_back(agents::cliCommand(
      "viz", "curve", "a DD-PPO model's learning curve (validation success and SPL against steps)", [](CLI::App& app) {
        auto dir = std::make_shared<std::string>();
        auto out = std::make_shared<std::string>();
        app.add_option("model_dir", *dir, "a DD-PPO model directory (its curve.csv)")->required();
        app.add_option("--out", *out, "picture to write (.png)")->required();
        app.callback([dir, out] {
          const std::string caption = "navbench viz curve " + std::filesystem::path(*dir).filename().string();
          const cv::Mat img = drawCurve(*dir, caption);
          if (!cv::imwrite(*out, img)) fail("cannot write '{}'", *out);
          std::printf("wrote %s\n", out->c_str());
        });
      }));
}

}  // namespace navbench::ddppo
