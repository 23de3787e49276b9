// Training of the BC baselines (BcConfig.h): features of every step and goal
// from the frozen encoder (cached in the model directory), maps built along
// each trajectory for bc_metric_map, then learn::Trainer over precomputed
// inputs (no frames rendered per epoch).
#include "agents/bc/BcConfig.h"
#include "agents/bc/BcManifest.h"

#include "core/PortablePath.h"
#include "agents/bc/BcNets.h"
#include "learn/LatentEncoder.h"
#include "learn/TorchIo.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "demos/FrameLoader.h"
#include "demos/Trajectory.h"
#include "learn/Trainer.h"
#include "learn/TorchThreads.h"

#include <torch/torch.h>

#include <malloc.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <set>

namespace navbench::bc {

namespace fs = std::filesystem;
using learn::Clock;

namespace {

int actionClass(sim::Action a) {
  switch (a) {
    case sim::Action::Stop: return kStop;
    case sim::Action::MoveForward: return kForward;
    case sim::Action::TurnLeft: return kLeft;
    case sim::Action::TurnRight: return kRight;
  }
  return kStop;
}

/// Every step's label, previous-action token and inflection weight, and where
/// each trajectory's steps lie in the set's order.
struct StepTable {
  std::vector<int64_t> action, previous;
  std::vector<float> weight;
  std::vector<size_t> first, length;
  std::vector<size_t> train, held;  ///< trajectory indices
  float coefficient = 1.0f;
};

StepTable stepTable(const demos::DemoFrames& data) {
  StepTable s;
  const auto& trajs = data.trajectories();
  const std::vector<std::string> held_ids = demos::heldOutHomes(trajs, 10);
  const std::set<std::string> held(held_ids.begin(), held_ids.end());
  size_t at = 0, steps = 0, inflections = 0;
  std::vector<std::vector<int>> classes(trajs.size());
  for (size_t k = 0; k < trajs.size(); ++k) {
    const demos::Trajectory& t = trajs[k];
    if (t.kind != demos::TrajectoryKind::ShortestPath || !t.goal)
      fail("BC training needs a shortest-path set (navbench demos generate --kind shortest-path); trajectory {} of "
           "'{}' is {}", k, t.scene_id, demos::trajectoryKindName(t.kind));
    s.first.push_back(at);
    s.length.push_back(t.decisions.size());
    at += t.decisions.size();
    (held.count(t.scene_id) ? s.held : s.train).push_back(k);
    for (const demos::Decision& d : t.decisions) classes[k].push_back(actionClass(d.actions[0]));
    if (!held.count(t.scene_id)) {
      steps += classes[k].size();
      for (size_t i = 0; i < classes[k].size(); ++i) inflections += i == 0 || classes[k][i] != classes[k][i - 1];
    }
  }
  s.coefficient = inflections > 0 ? static_cast<float>(steps) / static_cast<float>(inflections) : 1.0f;
  for (size_t k = 0; k < trajs.size(); ++k) {
    const std::vector<float> w = inflectionWeights(classes[k], s.coefficient);
    for (size_t i = 0; i < classes[k].size(); ++i) {
      s.action.push_back(classes[k][i]);
      s.previous.push_back(i == 0 ? kStartToken : 1 + classes[k][i - 1]);
      s.weight.push_back(w[i]);
    }
  }
  return s;
}

/// The egocentric map of every step (d.size() x size x size cells), built
/// along each trajectory from depth rendered at the map's sample size.
std::vector<uint8_t> buildMaps(const demos::DemoFrames& d, const StepTable& s, const MetricMapConfig& config,
                               int workers) {
  const size_t cells = static_cast<size_t>(config.size) * static_cast<size_t>(config.size);
  std::vector<uint8_t> maps(d.size() * cells);
  std::vector<std::vector<size_t>> batches;
  for (size_t k = 0; k < s.first.size(); ++k) {
    batches.emplace_back(s.length[k]);
    std::iota(batches.back().begin(), batches.back().end(), s.first[k]);
  }
  demos::FramePrefetcher loader(d, std::move(batches), config.sample_width, config.sample_height, workers);
  ImageBatch b;
  MetricMap map(config);
  size_t done = 0;
  const auto t0 = learn::Clock::now();
  const size_t plane = static_cast<size_t>(config.sample_width) * static_cast<size_t>(config.sample_height);
  while (loader.next(b)) {
    map.reset();
    for (size_t k = 0; k < b.count(); ++k) {
      const cv::Mat depth(config.sample_height, config.sample_width, CV_32FC1, b.rgbd.data() + (4 * k + 3) * plane);
      const sim::Pose& pose = d.decision(b.samples[k]).pose;
      map.add(depth, pose);
      map.egocentric(pose, &maps[b.samples[k] * cells]);
    }
    done += b.count();
    learn::stageProgress("train bc: maps", done, d.size(), t0);
  }
  return maps;
}

/// Inputs and a forward pass for either network, over precomputed features.
struct Learner {
  BcKind kind;
  const StepTable& steps;
  const std::vector<float>& features;  // per step
  const std::vector<float>& goals;     // per trajectory
  const std::vector<uint8_t>& maps;    // per step (bc_metric_map)
  std::vector<int> trajectory_of;      // per step
  int64_t dim;
  int size;
  BcGruNet gru{nullptr};
  BcMapNet mapnet{nullptr};

  torch::nn::Module& module() { return gru ? static_cast<torch::nn::Module&>(*gru) : *mapnet; }

  /// Logits, labels and weights of a batch: trajectory indices (bc_gru, each
  /// padded to the longest, padding weighing 0) or step indices.
  std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> forward(const std::vector<size_t>& batch) {
    const int64_t B = static_cast<int64_t>(batch.size());
    if (kind == BcKind::Gru) {
      int64_t T = 0;
      for (size_t k : batch) T = std::max<int64_t>(T, static_cast<int64_t>(steps.length[k]));
      torch::Tensor x = torch::zeros({B, T, dim}), g = torch::empty({B, dim});
      torch::Tensor prev = torch::zeros({B, T}, torch::kInt64), y = torch::zeros({B, T}, torch::kInt64);
      torch::Tensor w = torch::zeros({B, T});
      for (int64_t i = 0; i < B; ++i) {
        const size_t k = batch[static_cast<size_t>(i)], first = steps.first[k];
        const int64_t L = static_cast<int64_t>(steps.length[k]);
        std::memcpy(x[i].data_ptr<float>(), &features[first * static_cast<size_t>(dim)],
                    static_cast<size_t>(L * dim) * sizeof(float));
        std::memcpy(g[i].data_ptr<float>(), &goals[k * static_cast<size_t>(dim)], static_cast<size_t>(dim) * sizeof(float));
        std::memcpy(prev[i].data_ptr<int64_t>(), &steps.previous[first], static_cast<size_t>(L) * sizeof(int64_t));
        std::memcpy(y[i].data_ptr<int64_t>(), &steps.action[first], static_cast<size_t>(L) * sizeof(int64_t));
        std::memcpy(w[i].data_ptr<float>(), &steps.weight[first], static_cast<size_t>(L) * sizeof(float));
      }
      torch::Tensor h = torch::zeros({2, B, gru->hidden});
      return {gru->forward(x, g, prev, h).reshape({-1, 4}), y.reshape({-1}), w.reshape({-1})};
    }
    const size_t cells = static_cast<size_t>(size) * static_cast<size_t>(size);
    std::vector<uint8_t> m(static_cast<size_t>(B) * cells);
    torch::Tensor x = torch::empty({B, dim}), g = torch::empty({B, dim});
    torch::Tensor prev = torch::empty({B}, torch::kInt64), y = torch::empty({B}, torch::kInt64), w = torch::empty({B});
    for (int64_t i = 0; i < B; ++i) {
      const size_t s = batch[static_cast<size_t>(i)];
      std::memcpy(&m[static_cast<size_t>(i) * cells], &maps[s * cells], cells);
      std::memcpy(x[i].data_ptr<float>(), &features[s * static_cast<size_t>(dim)], static_cast<size_t>(dim) * sizeof(float));
      std::memcpy(g[i].data_ptr<float>(), &goals[static_cast<size_t>(trajectory_of[s]) * static_cast<size_t>(dim)],
                  static_cast<size_t>(dim) * sizeof(float));
      prev[i] = steps.previous[s];
      y[i] = steps.action[s];
      w[i] = steps.weight[s];
    }
    return {mapnet->forward(mapChannels(m.data(), B, size), x, g, prev), y, w};
  }

  /// Weighted loss and per-step accuracy (padding excluded) over `batches`, no gradient.
  std::pair<double, double> score(const std::vector<std::vector<size_t>>& batches) {
    torch::NoGradGuard no_grad;
    module().eval();
    double loss = 0.0, weight = 0.0, right = 0.0, total = 0.0;
    for (const auto& b : batches) {
      auto [logits, y, w] = forward(b);
      const torch::Tensor ce = torch::nn::functional::cross_entropy(
          logits, y, torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kNone));
      loss += (ce * w).sum().item<double>();
      weight += w.sum().item<double>();
      const torch::Tensor real = w > 0;
      right += (logits.argmax(1).eq(y) & real).sum().item<double>();
      total += real.sum().item<double>();
    }
    return {weight > 0 ? loss / weight : 0.0, total > 0 ? right / total : 0.0};
  }
};

/// What a batch holds: trajectories (bc_gru) or their steps (bc_metric_map).
std::vector<size_t> unitsOf(const StepTable& s, const std::vector<size_t>& trajectories, BcKind kind) {
  std::vector<size_t> out;
  for (size_t k : trajectories) {
    if (kind == BcKind::Gru) {
      out.push_back(k);
    } else {
      for (size_t i = 0; i < s.length[k]; ++i) out.push_back(s.first[k] + i);
    }
  }
  return out;
}

}  // namespace

BcTrainResult trainBc(const demos::DemoFrames& data, const BcTrainRequest& r) {
  const auto t0 = learn::Clock::now();
  // Keep freed tensor memory in the heap: glibc otherwise maps and unmaps
  // every large batch tensor, and the page faults made the map network's
  // training 6x slower (38% system time). A training process only.
  if (mallopt(M_MMAP_THRESHOLD, 32 << 20) != 1 || mallopt(M_TRIM_THRESHOLD, 1 << 30) != 1)
    std::fprintf(stderr, "train %s: mallopt refused: large tensors stay mmap'd (slower)\n", bcKindName(r.kind));
  learn::configureTorchThreads(r.threads > 0 ? r.threads : 2);
  const fs::path out(r.out);
  fs::create_directories(out);
  if (!r.resume && fs::exists(out / "model.json"))
    fail("'{}' already holds a trained model; pass --resume or choose another --out", out.string());
  const StepTable steps = stepTable(data);
  if (steps.train.empty()) fail("BC training: no trajectory left to train on in '{}'", r.demos_dir);

  // The frozen encoder: its HLM directory is recorded relative to the model.
  const fs::path encoder_dir = fs::absolute(r.encoder);
  const fs::path encoder_weights = encoder_dir / "smog" / "encoder.pt";
  if (!fs::exists(encoder_dir / "model.json") || !fs::exists(encoder_weights))
    fail("--encoder '{}' is not a trained HLM directory (model.json and smog/encoder.pt)", r.encoder);
  std::unique_ptr<learn::LatentEncoder> encoder = learn::loadLatentEncoder(encoder_dir.string(), "smog", r.threads);
  const std::string encoder_hash = fileFnv1aHex(encoder_weights.string());
  const std::vector<float> features =
      learn::encodeAllCached(data, *encoder, (out / "features.f32").string(), r.render_workers, "train bc: features");
  const std::vector<float> goals =
      learn::encodeAllCached(demos::goalFrames(data), *encoder, (out / "goal_features.f32").string(), r.render_workers,
                             "train bc: goal features");
  std::vector<uint8_t> maps;
  if (r.kind == BcKind::MetricMap) maps = buildMaps(data, steps, r.map, r.render_workers);

  torch::manual_seed(r.seed);
  Learner L{r.kind, steps, features, goals, maps, {}, encoder->dimension(), r.map.size};
  for (size_t k = 0; k < steps.first.size(); ++k)
    for (size_t i = 0; i < steps.length[k]; ++i) L.trajectory_of.push_back(static_cast<int>(k));
  if (r.kind == BcKind::Gru)
    L.gru = BcGruNet(encoder->dimension(), r.preset.hidden);
  else
    L.mapnet = BcMapNet(encoder->dimension(), r.preset.map_width, r.preset.hidden);
  torch::optim::Adam optimizer(L.module().parameters(), torch::optim::AdamOptions(r.preset.lr));

  const std::vector<size_t> train_units = unitsOf(steps, steps.train, r.kind);
  const std::vector<size_t> held_units = unitsOf(steps, steps.held, r.kind);
  const size_t batch = static_cast<size_t>(r.preset.batch);
  learn::TrainerConfig tc;
  tc.out = r.out;
  tc.epochs = r.preset.epochs;
  tc.batch_size = r.preset.batch;
  tc.seed = r.seed;
  tc.resume = r.resume;
  tc.render = false;
  tc.label = std::string("train ") + bcKindName(r.kind);
  tc.settings = {{"kind", bcKindName(r.kind)}, {"preset", bcPresetJson(r.preset)}, {"encoder_fnv1a64", encoder_hash},
                 {"steps", data.size()}, {"seed", r.seed}};
  tc.plan = learn::shuffledPlan(train_units, batch);
  learn::Trainer trainer(tc, L.module(), optimizer);
  const std::vector<std::vector<size_t>> held_batches = splitBatches(held_units, batch);
  trainer.fit(
      data,
      [&](const ImageBatch& b) {
        L.module().train();
        auto [logits, y, w] = L.forward(b.samples);
        const torch::Tensor ce = torch::nn::functional::cross_entropy(
            logits, y, torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kNone));
        const torch::Tensor loss = (ce * w).sum() / w.sum();
        optimizer.zero_grad();
        loss.backward();
        optimizer.step();
        return loss.item<double>();
      },
      held_batches.empty() ? learn::Trainer::Validate{} : [&] { return L.score(held_batches).first; });

  BcTrainResult result;
  result.train_accuracy = L.score(splitBatches(train_units, batch)).second;
  result.held_out_accuracy = held_batches.empty() ? std::nan("") : L.score(held_batches).second;
  learn::saveModule(L.module(), out / "net.pt");

  BcManifest m;
  m.kind = r.kind;
  m.preset = r.preset;
  m.seed = r.seed;
  if (r.kind == BcKind::MetricMap) m.map = r.map;
  m.feature_dim = encoder->dimension();
  m.inflection_coefficient = steps.coefficient;
  m.encoder_hlm = fs::relative(encoder_dir, fs::absolute(out)).string();
  m.encoder_weights_fnv1a64 = encoder_hash;
  m.weights_fnv1a64 = fileFnv1aHex((out / "net.pt").string());
  m.deviations_from_paper =
      learn::deviationsFromPaper(bcPresetJson(bcPreset("paper", r.kind)), bcPresetJson(r.preset), "preset").dump();
  const fs::path manifest = fs::path(r.demos_dir) / "manifest.json";
  m.demos = pathName(r.demos_dir);
  m.demos_manifest_fnv1a64 = fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none");
  m.trajectories = steps.first.size();
  m.steps = data.size();
  m.train_trajectories = steps.train.size();
  m.held_out_trajectories = steps.held.size();
  for (const learn::EpochRecord& e : trainer.history()) m.history.push_back({e.epoch, e.loss, e.seconds, e.val_loss});
  m.train_accuracy = result.train_accuracy;
  m.held_out_accuracy = result.held_out_accuracy;
  m.train_seconds = trainer.wallSeconds();
  m.resumed = r.resume;
  m.resumed_from_epoch = trainer.resumedFromEpoch();  // 0: no checkpoint was resumed
  m.git_revision = r.provenance.value("git_revision", std::string("unknown"));
  m.provenance = r.provenance.dump();
  result.seconds = learn::secondsSince(t0);
  m.seconds_this_session = result.seconds;
  result.model_json = (out / "model.json").string();
  writeBcManifest(result.model_json, m);
  return result;
}

}  // namespace navbench::bc
