// `navbench hlm clusters --demos DIR --scenes TRAIN_DIR --out MODEL_DIR
//  [--alpha A | --calibrate [--alphas LIST]] [--detector sift|orb]
//  [--max-features N] [--width W --height H] [--share-per-home]
//  [--limit-trajectories N] [--limit-homes N] [--threads K] [--json]`:
// FeudalNav's high-level manager clusters of a demonstration set
// (agents/feudalnav/train/ClusterDemos.h); writes MODEL_DIR/clusters.json.
// `navbench bench hlm-match ...`: describe_ms and match_ms of SIFT and ORB
// on a set's frames.
#include "agents/feudalnav/train/ClusterDemos.h"
#include "apps/Commands.h"
#include "eval/RunDirectory.h"

#include <memory>

namespace navbench::app {

void registerHlmCommand(CLI::App& app) {
  CLI::App* hlm = app.add_subcommand("hlm", "FeudalNav's high-level manager: keypoint clusters");
  hlm->require_subcommand(1);
  auto o = std::make_shared<feudalnav::ClustersOptions>();
  CLI::App* cmd = hlm->add_subcommand("clusters", "cluster a demonstration set's frames by keypoint matches");
  cmd->add_option("--demos", o->demos, "demonstration set (navbench demos generate)")->required();
  cmd->add_option("--scenes", o->scenes, "directory of the homes it was made in (.glb)")->required();
  cmd->add_option("--out", o->out, "model directory: clusters.json is written there")->required();
  cmd->add_option("--alpha", o->alpha, "confidence a frame needs to join a centre (default: calibrated, ORB 0.35, SIFT 0.75)");
  cmd->add_flag("--calibrate", o->calibrate, "sweep --alphas and keep the one nearest 23 clusters per 315 frames at purity >= 0.9");
  cmd->add_option("--alphas", o->alphas, "the calibration grid")->delimiter(',')->capture_default_str();
  cmd->add_option("--detector", o->detector, "sift or orb")->capture_default_str();
  cmd->add_option("--max-features", o->max_features, "keypoints kept per frame")->capture_default_str();
  cmd->add_option("--width", o->width, "frame width")->capture_default_str();
  cmd->add_option("--height", o->height, "frame height")->capture_default_str();
  cmd->add_flag("--share-per-home", o->share, "one set of centres per home, shared by its trajectories");
  cmd->add_option("--limit-trajectories", o->limit, "the set's first N trajectories (0 = all)")->capture_default_str();
  cmd->add_option("--limit-homes", o->homes, "only the trajectories of the first N homes by scene id (0 = all)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "describing and matching threads (0 = one per core)")->capture_default_str();
  cmd->add_flag("--json", o->json, "one JSON line (clusters.json without the per-frame lists)");
  cmd->callback([o] {
    o->provenance = nlohmann::json::parse(eval::processProvenanceJson());
    feudalnav::clusterDemos(*o);
  });
}

void registerBenchHlmMatchCommand(CLI::App& bench) {
  auto o = std::make_shared<feudalnav::MatchBenchOptions>();
  CLI::App* cmd = bench.add_subcommand("hlm-match", "keypoint describe_ms and match_ms, SIFT and ORB");
  cmd->add_option("--demos", o->demos, "demonstration set whose first frames are used")->required();
  cmd->add_option("--scenes", o->scenes, "directory of the homes it was made in (.glb)")->required();
  cmd->add_option("--frames", o->frames, "frames described")->capture_default_str();
  cmd->add_option("--pairs", o->pairs, "pairs matched, each of neighbours and of random pairs")->capture_default_str();
  cmd->add_option("--width", o->width, "frame width")->capture_default_str();
  cmd->add_option("--height", o->height, "frame height")->capture_default_str();
  cmd->add_option("--max-features", o->max_features, "keypoints kept per frame")->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "runs of each measurement; the fastest is reported")->capture_default_str();
  cmd->add_option("--cv-threads", o->cv_threads,
                  "OpenCV's threads (-1 = its default; 1: one match per core, as clustering runs them)")
      ->capture_default_str();
  cmd->add_option("--min-confidence", o->min_confidence,
                  "alpha for random_min_confidence and by_pose (-1 = each detector's calibrated alpha)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "one JSON line");
  cmd->callback([o] { feudalnav::benchHlmMatch(*o); });
}

}  // namespace navbench::app
