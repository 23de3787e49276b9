// What FeudalNav brings to the torch plugin (PluginRegistry.h): the agent
// `feudalnav`, `train hlm`, `train feudalnav`, `train clicknet`, and the
// high-level manager's figures (`viz latent`, `viz mpm`, `bench hlm`).
#include "agents/feudalnav/train/FeudalNavPlugin.h"

#include "agents/PluginCli.h"
#include "agents/feudalnav/FeudalNavAgent.h"
#include "agents/feudalnav/train/FeudalNavPipeline.h"
#include "agents/feudalnav/train/RecognitionBench.h"
#include "agents/feudalnav/train/HlmFigures.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <utility>

namespace navbench::feudalnav {

void registerFeudalNavPlugin(agents::PluginRegistry& r) {
  // FeudalNav, its confirmed stop, its calibration rollouts, then its
  // component oracles (privileged: the bounds of its stop and waypoint tiers).
  FeudalNavVariant confirm, no_stop, pose_check;
  confirm.confirm = true;
  no_stop.no_stop = true;
  pose_check.pose_check = true;
  const FeudalNavVariant kVariants[] = {{}, confirm, no_stop, pose_check, {true, false}, {false, true}, {true, true}};
  for (const FeudalNavVariant& v : kVariants)
    r.agents.add(describeFeudalNavAgent(&loadFeudalNavModel, NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/model.json", v));
  const auto provenance = r.provenance_json;
  r.commands.push_back(agents::cliCommand(
      "train", "hlm", "FeudalNav's high-level manager: clusters, SMoG, isomap, imitator", [provenance](CLI::App& app) {
        auto o = std::make_shared<TrainHlmOptions>();
        CLI::App* cmd = &app;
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
        cmd->add_option("--instance-weight", o->instance_weight,
                        "map lever: SMoG's loss gains this x InfoNCE over the batch (0 = off, the paper's)")
            ->capture_default_str();
        cmd->add_option("--isomap-neighbours", o->isomap_neighbours, "map lever: Isomap's k (0 = the preset's)")
            ->capture_default_str();
        cmd->add_option("--temporal-window", o->temporal_window,
                        "map lever: runs of N consecutive decisions are positives too (0 = off, the paper's)")
            ->capture_default_str();
        cmd->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
        cmd->add_option("--threads", o->threads, "torch and matching threads (0 = one per core)")->capture_default_str();
        cmd->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
        cmd->add_flag("--resume", o->resume, "continue: finished stages and epochs are kept");
        cmd->callback([o, provenance] {
          o->provenance = nlohmann::json::parse(provenance());
          trainHlmModel(*o);
        });
      }));
  r.commands.push_back(agents::cliCommand(
      "train", "feudalnav", "FeudalNav end to end: HLM, WayNets, Cl worker, goal thresholds",
      [provenance](CLI::App& app) {
        auto o = std::make_shared<TrainFeudalNavOptions>();
        CLI::App* cmd = &app;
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
        cmd->add_option("--waynet-head", o->waynet_head,
            "WayNet's output: regression (the paper's) or heatmap (a grid of cells, cross-entropy)");
        cmd->add_option("--episodes", o->episodes, "goal calibration: train-home episodes (0 = the preset's)")
            ->capture_default_str();
        cmd->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
        cmd->add_option("--threads", o->threads, "torch threads (0 = one per core)")->capture_default_str();
        cmd->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
        cmd->add_flag("--resume", o->resume, "continue: finished stages and epochs are kept");
        cmd->callback([o, provenance] {
          o->provenance = nlohmann::json::parse(provenance());
          trainFeudalNavModel(*o);
        });
      }));
  r.commands.push_back(agents::cliCommand(
      "train", "clicknet", "predict the expert's click from the RGB-D frame", [provenance](CLI::App& app) {
        auto o = std::make_shared<TrainClickNetOptions>();
        CLI::App* cmd = &app;
        cmd->add_option("--demos", o->demos, "demonstration set (navbench demos generate)")->required();
        cmd->add_option("--scenes", o->scenes, "directory of the homes it was made in (.glb)")->required();
        cmd->add_option("--out", o->out, "model directory (model.json, model.pt, checkpoints/)")->required();
        cmd->add_option("--preset", o->preset, "quick, cpu or paper")->capture_default_str();
        cmd->add_option("--epochs", o->epochs, "total epochs (0 = the preset's)")->capture_default_str();
        cmd->add_option("--seed", o->seed, "initialisation and shuffling seed")->capture_default_str();
        cmd->add_option("--threads", o->threads, "torch intra-op threads (0 = one per core)")->capture_default_str();
        cmd->add_option("--workers", o->workers, "frame-rendering threads")->capture_default_str();
        cmd->add_flag("--resume", o->resume, "continue from the newest checkpoint in --out");
        cmd->callback([o, provenance] {
          o->provenance = nlohmann::json::parse(provenance());
          trainClickNetModel(*o);
        });
      }));
  r.commands.push_back(agents::cliCommand(
      "bench", "recognition", "the goal recogniser as a classifier on train-home validation frames: precision, recall, bands, aliasing",
      [provenance](CLI::App& app) {
        auto o = std::make_shared<RecognitionBenchOptions>();
        CLI::App* cmd = &app;
        cmd->add_option("--scenes", o->scenes, "train homes (.glb; test homes are refused)")->required();
        cmd->add_option("--model", o->model, "a FeudalNav model.json (its goal thresholds and HLM)")
            ->default_val(NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/model.json");
        cmd->add_option("--out", o->out, "directory for recognition.json and recognition_pr.png")->required();
        cmd->add_option("--episodes", o->episodes, "validation episodes")->capture_default_str();
        cmd->add_option("--homes", o->homes, "train homes they are made in")->capture_default_str();
        cmd->add_option("--seed", o->seed, "their generator seed (goal calibration uses 101)")->capture_default_str();
        cmd->add_option("--threads", o->threads, "threads (0 = one per core)")->capture_default_str();
        cmd->add_flag("--json", o->json, "print the figures as JSON");
        cmd->add_option("--detector", o->detector, "matcher's detector: orb, sift or akaze (default: the model's)");
        cmd->add_option("--filter", o->filter, "tentative matches: ratio or gms (default: the model's)");
        cmd->add_option("--features", o->max_features, "keypoints per image (default: the model's)");
        cmd->add_option("--saturation", o->inlier_saturation, "inliers at which confidence saturates (default: the model's)");
        cmd->add_flag("--recalibrate", o->recalibrate, "choose the thresholds for this matcher first, on other train-home episodes");
        cmd->add_option("--calibration-seed", o->calibration_seed, "their generator seed")->capture_default_str();
        cmd->add_option("--trajectories", o->trajectories,
                        "frames at the poses of RUN_DIR/trajectories (eval --trajectories on train-home episodes)");
        cmd->add_option("--every", o->every, "with --trajectories: every N-th pose")->capture_default_str();
        cmd->add_option("--episode-budget", o->episode_budget,
                        "with --trajectories of feudalnav+nostop: replay the stop rule per episode and choose "
                        "feudalnav+posecheck's pose_stop_m, first stops beyond 1 m in at most this fraction of the episodes");
        cmd->add_option("--write-model", o->write_model,
                        "with --episode-budget: write the model's model.json with that pose_stop_m here");
        cmd->callback([o, provenance] {
          o->provenance = nlohmann::json::parse(provenance());
          benchRecognition(*o);
        });
      }));
  registerHlmFigureCommands(r);
}

}  // namespace navbench::feudalnav
