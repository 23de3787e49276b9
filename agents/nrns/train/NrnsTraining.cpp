// Training of NRNS's networks (NrnsConfig.h) on a shortest-path set made in
// train homes: the frozen encoder's features of every step and goal (cached
// in the model directory), each walk's explored nodes and their ghosts
// (depth re-rendered), the GCN's graph samples and the heads' view-goal
// pairs labelled by each home's geodesic (NrnsData.h), then learn::Trainer
// over those precomputed inputs. A batch mixes graphs and pairs; its loss is
// the GCN's MSE on ghost nodes plus the switch's (BCE, and SmoothL1 on
// closeness and bearing of its positives) plus the goal head's (SmoothL1 on
// rho and phi of the switch's positives).
#include "agents/nrns/NrnsConfig.h"
#include "agents/nrns/NrnsNetworks.h"
#include "agents/nrns/train/NrnsData.h"
#include "agents/nrns/train/NrnsFit.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "core/PortablePath.h"
#include "demos/FrameLoader.h"
#include "demos/Trajectory.h"
#include "learn/LatentEncoder.h"
#include "learn/TorchIo.h"
#include "learn/TorchThreads.h"
#include "learn/Trainer.h"

#include <torch/torch.h>

#include <malloc.h>

#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <set>

namespace navbench::nrns {

namespace fs = std::filesystem;

namespace {

/// What NRNS does that navbench does differently, beyond the presets.
const std::vector<std::string>& methodDeviations() {
  static const std::vector<std::string> d = {
      "features: FeudalNav's frozen SMoG encoder trained in navbench's train homes, 128-d (NRNS: ResNet-18 "
      "Places365, 512-d)",
      "data: shortest-path walks of image-goal episodes in the train homes, one goal a walk (NRNS: A->B->C "
      "walks, goals drawn near each node)",
      "graph samples: explored nodes every node_every steps of a walk (NRNS: affinity propagation over features "
      "and positions)",
      "ghost feature 0.5 in training and at test (NRNS: zeros in training, 0.5 at test)",
      "the goal head trains on the switch's positives (NRNS's filter keeps only pairs within every tier at once)",
      "one optimiser and one batch stream for the three networks (NRNS: three separate trainings)",
  };
  return d;
}

/// The set's units: graph samples first, then view-goal pairs.
struct Units {
  std::vector<GraphSample> graphs;
  std::vector<PairSample> pairs;
  std::vector<size_t> train, held;  ///< unit indices
  size_t trajectoryOf(size_t unit) const {
    return unit < graphs.size() ? graphs[unit].goal : pairs[unit - graphs.size()].trajectory;
  }
  /// `units` as indices into graphs and into pairs.
  std::pair<std::vector<size_t>, std::vector<size_t>> split(const std::vector<size_t>& units) const {
    std::pair<std::vector<size_t>, std::vector<size_t>> out;
    for (size_t u : units) u < graphs.size() ? out.first.push_back(u) : out.second.push_back(u - graphs.size());
    return out;
  }
};

struct Learner {
  const Units& units;
  const std::vector<float>& features;  // per decision
  const std::vector<float>& goals;     // per trajectory
  size_t dim;
  NrnsNetworks nets;

  /// The batch's loss: the GCN's on its graphs plus the heads' on its pairs.
  torch::Tensor loss(const std::vector<size_t>& batch) {
    const auto [g, p] = units.split(batch);
    torch::Tensor total = torch::zeros({});
    if (!g.empty()) total = total + ghostLoss(nets->gcn, batchGraphs(units.graphs, g, goals));
    if (!p.empty()) total = total + pairLoss(p);
    return total;
  }

  /// Current and goal features of pairs `p`, and their labels.
  std::tuple<torch::Tensor, torch::Tensor, torch::Tensor, torch::Tensor> pairInputs(const std::vector<size_t>& p) const {
    const auto n = static_cast<int64_t>(p.size()), d = static_cast<int64_t>(dim);
    torch::Tensor cur = torch::empty({n, d}), goal = torch::empty({n, d});
    torch::Tensor near = torch::empty({n}), target = torch::empty({n, 3});  // closeness, rho, phi
    for (int64_t i = 0; i < n; ++i) {
      const PairSample& s = units.pairs[p[static_cast<size_t>(i)]];
      std::memcpy(cur[i].data_ptr<float>(), &features[s.decision * dim], dim * sizeof(float));
      const float* g = s.goal_decision == PairSample::kWalkGoal ? &goals[s.trajectory * dim]
                                                                 : &features[s.goal_decision * dim];
      std::memcpy(goal[i].data_ptr<float>(), g, dim * sizeof(float));
      near[i] = s.label.near ? 1.0f : 0.0f;
      target[i][0] = s.label.closeness;
      target[i][1] = s.label.rho;
      target[i][2] = s.label.phi;
    }
    return {cur, goal, near, target};
  }

  torch::Tensor pairLoss(const std::vector<size_t>& p) {
    auto [cur, goal, near, target] = pairInputs(p);
    const SwitchOutput sw = nets->switch_head->forward(cur, goal);
    torch::Tensor l = torch::binary_cross_entropy_with_logits(sw.switch_logit, near);
    const torch::Tensor pos = near > 0.5f;
    if (pos.any().item<bool>()) {
      const torch::Tensor t = target.index({pos});
      const torch::Tensor bearing = torch::stack({torch::cos(t.select(1, 2)), torch::sin(t.select(1, 2))}, 1);
      l = l + torch::smooth_l1_loss(sw.closeness.index({pos}), t.select(1, 0)) +
          torch::smooth_l1_loss(sw.bearing.index({pos}), bearing);
      const torch::Tensor g = nets->goal_head->forward(cur.index({pos}), goal.index({pos}));
      l = l + torch::smooth_l1_loss(g.select(1, 0), t.select(1, 1)) + torch::smooth_l1_loss(g.select(1, 1), t.select(1, 2));
    }
    return l;
  }

  double meanLoss(const std::vector<std::vector<size_t>>& batches) {
    torch::NoGradGuard no_grad;
    nets->eval();
    double sum = 0.0;
    for (const auto& b : batches) sum += loss(b).item<double>();
    return batches.empty() ? std::nan("") : sum / static_cast<double>(batches.size());
  }

  /// The held-out figures: the GCN's MSE and how often its best ghost is the
  /// label's best; the switch's accuracy, precision and recall at `threshold`;
  /// the goal head's mean errors on the switch's positives.
  nlohmann::json figures(const std::vector<size_t>& held, float threshold) {
    torch::NoGradGuard no_grad;
    nets->eval();
    const auto [g, p] = units.split(held);
    nlohmann::json j = {{"graphs", g.size()}, {"pairs", p.size()}};
    double se = 0.0, ghosts = 0.0, picks = 0.0;
    for (size_t i : g) {
      const GraphSample& s = units.graphs[i];
      const GraphInput in = graphInput(s.graph);
      const torch::Tensor goal = torch::from_blob(const_cast<float*>(&goals[s.goal * dim]), {static_cast<int64_t>(dim)});
      const torch::Tensor out = nets->gcn->forward(in.x, in.edges, in.edge_attr, goal)
                                    .slice(0, static_cast<int64_t>(s.graph.explored)).contiguous();
      const float* q = out.data_ptr<float>();
      size_t best = 0, truth = 0;
      for (size_t k = 0; k < s.labels.size(); ++k) {
        se += (q[k] - s.labels[k]) * (q[k] - s.labels[k]);
        if (q[k] > q[best]) best = k;
        if (s.labels[k] > s.labels[truth]) truth = k;
      }
      ghosts += static_cast<double>(s.labels.size());
      picks += s.labels[best] >= s.labels[truth] - 1e-6f;
    }
    j["ghost_mse"] = ghosts > 0 ? se / ghosts : std::nan("");
    j["best_ghost_agreement"] = g.empty() ? std::nan("") : picks / static_cast<double>(g.size());
    if (!p.empty()) {
      auto [cur, goal, near, target] = pairInputs(p);
      const torch::Tensor said = torch::sigmoid(nets->switch_head->forward(cur, goal).switch_logit) >= threshold;
      const torch::Tensor pos = near > 0.5f;
      const double tp = (said & pos).sum().item<double>(), fp = (said & ~pos).sum().item<double>();
      const double fn = (~said & pos).sum().item<double>();
      j["positive_share"] = pos.sum().item<double>() / static_cast<double>(p.size());
      j["switch_accuracy"] = said.eq(pos).sum().item<double>() / static_cast<double>(p.size());
      j["switch_precision"] = tp + fp > 0 ? tp / (tp + fp) : std::nan("");
      j["switch_recall"] = tp + fn > 0 ? tp / (tp + fn) : std::nan("");
      if (pos.any().item<bool>()) {
        const torch::Tensor est = nets->goal_head->forward(cur.index({pos}), goal.index({pos}));
        const torch::Tensor t = target.index({pos});
        j["goal_rho_error_m"] = (est.select(1, 0) - t.select(1, 1)).abs().mean().item<double>();
        j["goal_phi_error_deg"] = (est.select(1, 1) - t.select(1, 2)).abs().mean().item<double>() * 180.0 / M_PI;
      }
    }
    for (auto& [key, value] : j.items())
      if (value.is_number_float() && !std::isfinite(value.get<double>())) value = nullptr;
    return j;
  }
};

}  // namespace

NrnsTrainResult trainNrns(const demos::DemoFrames& data, const NrnsTrainRequest& r) {
  const auto t0 = learn::Clock::now();
  // Keep freed tensor memory in the heap (as the BC trainer: page faults of
  // re-mapped batch tensors cost more than the training).
  if (mallopt(M_MMAP_THRESHOLD, 32 << 20) != 1 || mallopt(M_TRIM_THRESHOLD, 1 << 30) != 1)
    std::fprintf(stderr, "train nrns: mallopt refused: large tensors stay mmap'd (slower)\n");
  sim::PoseNoise pose_noise_model;  // NRNS's sensor: from the true previous pose
  pose_noise_model.position_std_m = r.pose_noise_std_m;
  pose_noise_model.accumulate = false;
  sim::validate(pose_noise_model, "train nrns: --pose-noise-std");
  learn::configureTorchThreads(r.threads > 0 ? r.threads : 2);
  const fs::path out(r.out);
  fs::create_directories(out);
  if (!r.resume && fs::exists(out / "model.json"))
    fail("'{}' already holds a trained model; pass --resume or choose another --out", out.string());
  const auto& trajs = data.trajectories();
  for (size_t k = 0; k < trajs.size(); ++k)
    if (trajs[k].kind != demos::TrajectoryKind::ShortestPath || !trajs[k].goal)
      fail("NRNS training needs a shortest-path set (navbench demos generate --kind shortest-path); trajectory {} of "
           "'{}' is {}", k, trajs[k].scene_id, demos::trajectoryKindName(trajs[k].kind));

  const fs::path encoder_dir = fs::absolute(r.encoder);
  const fs::path encoder_weights = encoder_dir / "smog" / "encoder.pt";
  if (!fs::exists(encoder_dir / "model.json") || !fs::exists(encoder_weights))
    fail("--encoder '{}' is not a trained HLM directory (model.json and smog/encoder.pt)", r.encoder);
  std::unique_ptr<learn::LatentEncoder> encoder = learn::loadLatentEncoder(encoder_dir.string(), "smog", r.threads);
  const std::string encoder_hash = fileFnv1aHex(encoder_weights.string());
  const size_t dim = static_cast<size_t>(encoder->dimension());
  const std::vector<float> features = learn::encodeAllCached(data, *encoder, (out / "features.f32").string(),
                                                             r.render_workers, "train nrns: features");
  const std::vector<float> goals = learn::encodeAllCached(demos::goalFrames(data), *encoder,
                                                          (out / "goal_features.f32").string(), r.render_workers,
                                                          "train nrns: goal features");

  // The walks' graphs and pairs, labelled by each home's geodesic.
  auto stage = learn::Clock::now();
  WalkDataConfig wc;
  wc.node_every = static_cast<size_t>(r.preset.node_every);
  wc.workers = r.render_workers;
  wc.progress = [t0 = learn::Clock::now()](size_t done, size_t total) {
    learn::stageProgress("train nrns: nodes and ghosts", done, total, t0);
  };
  wc.seed = r.seed;
  wc.pose_noise = pose_noise_model;
  const nlohmann::json pose_noise = {{"position_std_m", pose_noise_model.position_std_m},
                                     {"accumulate", pose_noise_model.accumulate}};
  const std::vector<std::vector<WalkNode>> walks = walkNodes(data, features, dim, wc);
  std::fprintf(stderr, "train nrns: explored nodes and ghosts of %zu walks in %.1f s\n", walks.size(),
               learn::secondsSince(stage));
  stage = learn::Clock::now();
  const auto geodesics = homeGeodesics(data);
  Units units;
  units.graphs = graphSamples(data, walks, geodesics);
  const size_t pair_every = static_cast<size_t>(r.preset.pair_every);
  units.pairs = r.preset.pairs == "walk" ? walkPairs(data, geodesics, pair_every)
                                         : pairSamples(data, geodesics, pair_every);
  std::fprintf(stderr, "train nrns: %zu graphs and %zu view-goal pairs labelled in %.1f s\n", units.graphs.size(),
               units.pairs.size(), learn::secondsSince(stage));
  const std::vector<std::string> held_ids = demos::heldOutHomes(trajs, 10);
  const std::set<std::string> held(held_ids.begin(), held_ids.end());
  for (size_t u = 0; u < units.graphs.size() + units.pairs.size(); ++u)
    (held.count(trajs[units.trajectoryOf(u)].scene_id) ? units.held : units.train).push_back(u);
  if (units.train.empty()) fail("NRNS training: no sample left to train on in '{}'", r.demos_dir);

  torch::manual_seed(r.seed);
  Learner L{units, features, goals, dim, NrnsNetworks(static_cast<int64_t>(dim), r.preset.hidden)};
  torch::optim::Adam optimizer(L.nets->parameters(),
                               torch::optim::AdamOptions(r.preset.lr).weight_decay(r.preset.weight_decay));
  const size_t batch = static_cast<size_t>(r.preset.batch);
  learn::TrainerConfig tc;
  tc.out = r.out;
  tc.epochs = r.preset.epochs;
  tc.batch_size = r.preset.batch;
  tc.seed = r.seed;
  tc.resume = r.resume;
  tc.render = false;
  tc.label = "train nrns";
  tc.settings = {{"kind", "nrns"}, {"preset", nrnsPresetJson(r.preset)}, {"encoder_fnv1a64", encoder_hash},
                 {"steps", data.size()}, {"seed", r.seed}, {"pose_noise", pose_noise}};
  tc.plan = learn::shuffledPlan(units.train, batch);
  learn::Trainer trainer(tc, *L.nets, optimizer);
  const std::vector<std::vector<size_t>> held_batches = splitBatches(units.held, batch);
  trainer.fit(
      data,
      [&](const ImageBatch& b) {
        L.nets->train();
        const torch::Tensor l = L.loss(b.samples);
        optimizer.zero_grad();
        l.backward();
        optimizer.step();
        return l.item<double>();
      },
      held_batches.empty() ? learn::Trainer::Validate{} : [&] { return L.meanLoss(held_batches); });
  learn::saveModule(*L.nets, out / "nets.pt");

  NrnsTrainResult result;
  const NrnsPolicyConfig policy;
  result.held_out = L.figures(units.held, policy.switch_threshold);
  nlohmann::json history = nlohmann::json::array();
  for (const learn::EpochRecord& e : trainer.history())
    history.push_back({{"epoch", e.epoch}, {"loss", e.loss}, {"seconds", e.seconds},
                       {"val_loss", std::isnan(e.val_loss) ? nlohmann::json() : nlohmann::json(e.val_loss)}});
  nlohmann::json config = {{"preset", nrnsPresetJson(r.preset)},
                           {"seed", r.seed},
                           {"feature_dim", dim},
                           {"ghost_feature", kGhostFeature},
                           {"pose_noise", pose_noise}};
  const fs::path manifest = fs::path(r.demos_dir) / "manifest.json";
  nlohmann::json m = {
      {"kind", "nrns"},
      {"format", 1},
      {"config", config},
      {"policy", nrnsPolicyJson(policy)},
      {"encoder",
       {{"hlm", fs::relative(encoder_dir, fs::absolute(out)).string()},
        {"name", "smog"},
        {"frozen", true},
        {"weights_fnv1a64", encoder_hash},
        {"note", "FeudalNav's SMoG encoder trained in navbench's train homes (no Places365 weights offline)"}}},
      {"weights_fnv1a64", fileFnv1aHex((out / "nets.pt").string())},
      {"deviations_from_paper",
       {{"preset", learn::deviationsFromPaper(nrnsPresetJson(nrnsPreset("paper")), nrnsPresetJson(r.preset), "preset")},
        {"method", methodDeviations()}}},
      {"data",
       {{"demos", pathName(r.demos_dir)},
        {"manifest_fnv1a64", fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none")},
        {"trajectories", trajs.size()},
        {"steps", data.size()},
        {"graphs", units.graphs.size()},
        {"pairs", units.pairs.size()},
        {"train_units", units.train.size()},
        {"held_out_units", units.held.size()},
        {"held_out_homes", held_ids}}},
      {"history", history},
      {"held_out", result.held_out},
      {"train_seconds", trainer.wallSeconds()},
      {"resumed", r.resume},
      {"resumed_from_epoch", trainer.resumedFromEpoch()},
      {"git_revision", r.provenance.value("git_revision", std::string("unknown"))},
      {"provenance", r.provenance}};
  result.seconds = learn::secondsSince(t0);
  m["seconds_this_session"] = result.seconds;
  result.model_json = (out / "model.json").string();
  writeFileAtomic(result.model_json, m.dump(2) + "\n");
  return result;
}

}  // namespace navbench::nrns
