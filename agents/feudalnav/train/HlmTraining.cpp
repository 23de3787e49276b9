// `navbench train hlm`'s torch stages (HlmTraining.h): SMoG (and MoCo), the
// features, landmark Isomap and the isomap imitator.
#include "agents/feudalnav/train/HlmTraining.h"

#include "core/PortablePath.h"
#include "core/AtomicFile.h"

#include "agents/feudalnav/HlmManifest.h"
#include "agents/feudalnav/ImitatorNet.h"
#include "agents/feudalnav/LandmarkIsomap.h"
#include "learn/Contrastive.h"
#include "learn/LatentEncoder.h"
#include "agents/feudalnav/MemoryProxyMap.h"
#include "learn/TorchIo.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"
#include "core/Spearman.h"
#include "demos/Trajectory.h"
#include "learn/Trainer.h"
#include "learn/TorchThreads.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace navbench::feudalnav {

namespace fs = std::filesystem;

namespace {

constexpr double kMomentum = 0.99;   // m, both methods
constexpr double kGroupBeta = 0.99;  // SMoG's beta
constexpr double kSmogTau = 0.1;
constexpr double kMocoTau = 0.2;     // MoCo v2's temperature
constexpr int kDimension = kLatentDimension;

/// The RGB planes of a batch (a copy: count x 3 x H x W).
torch::Tensor rgbOf(const ImageBatch& b) {
  const torch::Tensor x = torch::from_blob(const_cast<float*>(b.rgbd.data()),
                                           {static_cast<int64_t>(b.count()), 4, b.height, b.width});
  return x.slice(1, 0, 3).contiguous();
}

learn::ContrastiveConfig contrastiveConfig(const HlmPreset& p, bool predictor) {
  learn::ContrastiveConfig c;
  c.encoder = learn::ResNetConfig{3, p.resnet_width, 0};
  c.hidden = p.hidden;
  c.dimension = kDimension;
  c.predictor = predictor;
  return c;
}

/// Which decisions train (their home is not held out).
std::vector<char> trainMask(const demos::DemoFrames& data, const std::vector<std::string>& held_out) {
  const std::set<std::string> held(held_out.begin(), held_out.end());
  std::vector<char> mask(data.size());
  for (size_t i = 0; i < data.size(); ++i) mask[i] = !held.count(data.trajectoryOf(i).scene_id);
  return mask;
}

/// Clusters with two or more training frames: the positives.
std::vector<std::vector<size_t>> positiveClusters(const std::vector<int>& cluster_of, const std::vector<char>& train) {
  std::map<int, std::vector<size_t>> by_id;
  for (size_t i = 0; i < cluster_of.size(); ++i)
    if (cluster_of[i] >= 0 && train[i]) by_id[cluster_of[i]].push_back(i);
  std::vector<std::vector<size_t>> out;
  for (auto& [id, members] : by_id)
    if (members.size() >= 2) out.push_back(std::move(members));
  return out;
}


}  // namespace

std::vector<std::vector<size_t>> temporalRuns(const std::vector<size_t>& trajectory_of, const std::vector<char>& train,
                                              int window) {
  if (window < 2) fail("temporal positives: a run of {} decisions (want >= 2)", window);
  std::vector<std::vector<size_t>> out;
  std::vector<size_t> run;
  size_t run_start = 0;  // the decision the run's window starts at
  auto close = [&] {
    if (run.size() >= 2) out.push_back(run);
    run.clear();
  };
  for (size_t i = 0; i < trajectory_of.size(); ++i) {
    if (i > 0 && (trajectory_of[i] != trajectory_of[i - 1] || i - run_start == static_cast<size_t>(window))) {
      close();
      run_start = i;
    }
    if (train[i]) run.push_back(i);
  }
  close();
  return out;
}

std::vector<std::vector<size_t>> planPairBatches(const std::vector<std::vector<size_t>>& clusters, size_t pairs,
                                                 std::mt19937_64& rng) {
  if (pairs < 2) fail("pair batches: need at least 2 pairs per batch, got {}", pairs);
  std::vector<std::pair<size_t, size_t>> anchors;  // (cluster, member)
  for (size_t c = 0; c < clusters.size(); ++c)
    for (size_t m = 0; m < clusters[c].size(); ++m) anchors.emplace_back(c, m);
  const std::vector<size_t> order = sampleOrder(anchors.size(), &rng);
  std::vector<std::vector<size_t>> out;
  std::vector<size_t> batch_a, batch_b, deferred, next_deferred;
  std::set<size_t> in_batch;
  auto take = [&](size_t k) {  // true when anchor k went in
    const auto [c, m] = anchors[k];
    if (in_batch.count(c)) return false;
    in_batch.insert(c);
    const std::vector<size_t>& members = clusters[c];
    size_t other = static_cast<size_t>(uniformIndex(rng, members.size() - 1));
    if (other >= m) ++other;
    batch_a.push_back(members[m]);
    batch_b.push_back(members[other]);
    return true;
  };
  auto flush = [&] {
    std::vector<size_t> b = batch_a;
    b.insert(b.end(), batch_b.begin(), batch_b.end());
    out.push_back(std::move(b));
    batch_a.clear();
    batch_b.clear();
    in_batch.clear();
    next_deferred.clear();
    for (size_t k : deferred)
      if (batch_a.size() == pairs || !take(k)) next_deferred.push_back(k);
    deferred.swap(next_deferred);
  };
  for (size_t k : order) {
    if (!take(k)) deferred.push_back(k);
    if (batch_a.size() == pairs) flush();
  }
  while (!deferred.empty() && deferred.size() + batch_a.size() >= pairs) {
    const size_t before = deferred.size() + batch_a.size();
    std::vector<size_t> left;
    left.swap(deferred);
    for (size_t k : left)
      if (batch_a.size() == pairs || !take(k)) deferred.push_back(k);
    if (batch_a.size() == pairs) flush();
    else if (deferred.size() + batch_a.size() == before) break;  // only repeats of a few clusters are left
  }
  if (batch_a.size() >= 2) flush();
  return out;
}

namespace {

/// SMoG or MoCo on the pairs, in `dir` (checkpoints, encoder.pt, encoder.json).
nlohmann::json trainContrastive(const demos::DemoFrames& data, const std::vector<std::vector<size_t>>& clusters,
                                const HlmTrainRequest& r, bool smog, const fs::path& dir) {
  const fs::path done = dir / "encoder.json";
  if (fs::exists(done)) {
    std::fprintf(stderr, "train hlm: %s: done already (%s)\n", smog ? "smog" : "moco", done.c_str());
    return learn::readJson(done);
  }
  const HlmPreset& p = r.preset;
  torch::manual_seed(r.seed * 2 + (smog ? 0 : 1));
  learn::ContrastiveNet net(contrastiveConfig(p, smog));
  const int bank = std::max(p.reinit_every * p.pairs, p.groups);
  learn::SmogState state(p.groups, kDimension, bank);
  learn::MocoQueue queue(p.moco_queue, kDimension);
  torch::nn::Module holder;
  holder.register_module("net", net);
  if (smog)
    holder.register_module("groups", state);
  else
    holder.register_module("queue", queue);
  std::vector<torch::Tensor> trainable;
  for (const torch::Tensor& t : net->parameters())
    if (t.requires_grad()) trainable.push_back(t);
  torch::optim::Adam optimizer(trainable, torch::optim::AdamOptions(p.lr));

  learn::TrainerConfig tc;
  tc.out = dir.string();
  tc.epochs = smog ? p.smog_epochs : p.moco_epochs;
  tc.batch_size = 2 * p.pairs;
  tc.width = p.width;
  tc.height = p.height;
  tc.render_workers = std::max(1, r.render_workers);
  tc.seed = r.seed;
  tc.resume = r.resume;
  tc.label = smog ? "train hlm: smog" : "train hlm: moco";
  tc.settings = hlmPresetJson(p);
  tc.settings["method"] = smog ? "smog" : "moco";
  tc.settings["seed"] = r.seed;
  tc.settings["decisions"] = data.size();
  tc.plan = [&clusters, &p](std::mt19937_64& rng) {
    return planPairBatches(clusters, static_cast<size_t>(p.pairs), rng);
  };
  learn::Trainer trainer(tc, holder, optimizer);
  trainer.restore();
  long long reinits = 0;
  trainer.fit(data, [&](const ImageBatch& b) {
    const torch::Tensor x = rgbOf(b);
    const int64_t n = x.size(0) / 2;
    torch::Tensor x0 = x.slice(0, 0, n), x1 = x.slice(0, n, 2 * n);
    torch::Tensor& iteration = smog ? state->iteration : queue->iteration;
    const int64_t it = iteration.item<int64_t>();
    if (it % 2 == 1) std::swap(x0, x1);  // the views swap every other step
    torch::Tensor loss, keys;
    if (smog) {
      const torch::Tensor z0 = net->project(x0);
      const torch::Tensor p0 = net->predict(z0);
      const torch::Tensor z1 = net->momentumProject(x1);
      const torch::Tensor a = learn::assignGroups(z1, state->groups);
      const torch::Tensor g = learn::updatedGroups(state->groups, z0, kGroupBeta);
      loss = learn::smogLoss(p0, g, a, kSmogTau);
      if (p.instance_weight > 0.0) loss = loss + p.instance_weight * learn::batchInfoNce(p0, z1, kMocoTau);
      {
        torch::NoGradGuard no_grad;
        state->groups.copy_(g);
      }
      state->remember(torch::nn::functional::normalize(z0.detach(), torch::nn::functional::NormalizeFuncOptions().dim(1)));
    } else {
      const torch::Tensor q = net->project(x0);
      const torch::Tensor k = net->momentumProject(x1);
      loss = learn::mocoLoss(q, k, queue->queue, kMocoTau);
      keys = k;
    }
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    if (!smog)  // after backward: the loss read the queue as it was
      queue->push(torch::nn::functional::normalize(keys, torch::nn::functional::NormalizeFuncOptions().dim(1)));
    net->momentumUpdate(kMomentum);
    iteration.fill_(it + 1);
    if (smog && (it + 1) % p.reinit_every == 0) {
      const torch::Tensor rows = state->bankRows();
      if (rows.size(0) >= p.groups) {
        torch::NoGradGuard no_grad;
        state->groups.copy_(learn::sphericalKMeans(rows, p.groups));
        net->copyToMomentum();
        ++reinits;
      }
    }
    return loss.item<double>();
  });
  learn::saveModule(*net, dir / "encoder.pt");
  nlohmann::json losses = nlohmann::json::array();
  for (const learn::EpochRecord& e : trainer.history()) losses.push_back(e.loss);
  size_t frames = 0;
  for (const auto& c : clusters) frames += c.size();
  nlohmann::json j = {{"method", smog ? "smog" : "moco"},
                      {"epochs", tc.epochs},
                      {"iterations", (smog ? state->iteration : queue->iteration).item<int64_t>()},
                      {"positive_clusters", clusters.size()},
                      {"positive_frames", frames},
                      {"loss_per_epoch", losses},
                      {"seconds", trainer.wallSeconds()},
                      {"weights_fnv1a64", fileFnv1aHex((dir / "encoder.pt").string())}};
  if (smog) j["group_reinitialisations_this_session"] = reinits;
  writeFileAtomic(done.string(), j.dump(2) + "\n");
  return j;
}

/// `held[i]`: point i is not fitted, only scored (R^2).
nlohmann::json fitImitator(const std::vector<float>& features, const Eigen::MatrixXf& target,
                           const std::vector<char>& held, const HlmTrainRequest& r, const fs::path& out, double* r2) {
  const HlmPreset& p = r.preset;
  const int64_t n = target.rows();
  std::vector<int64_t> fit_rows, held_rows;
  for (int64_t i = 0; i < n; ++i) (held[static_cast<size_t>(i)] ? held_rows : fit_rows).push_back(i);
  if (fit_rows.empty()) fail("imitator: every point is held out");
  const torch::Tensor X = torch::from_blob(const_cast<float*>(features.data()), {n, kDimension}).clone();
  // Eigen is column-major: the coordinates as n x 2 rows for torch.
  const Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor> target_rows = target.leftCols(2);
  const torch::Tensor Y = torch::from_blob(const_cast<float*>(target_rows.data()), {n, 2}).clone();
  const torch::Tensor fit_idx = torch::tensor(fit_rows, torch::kLong), held_idx = torch::tensor(held_rows, torch::kLong);
  const torch::Tensor Xf = X.index_select(0, fit_idx), Yf = Y.index_select(0, fit_idx);
  const torch::Tensor Xh = X.index_select(0, held_idx), Yh = Y.index_select(0, held_idx);

  torch::manual_seed(r.seed + 3);
  ImitatorNet net;
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(p.imitator_lr));
  const fs::path ckpt = out / "imitator_checkpoint.pt";
  int first = 0;
  std::vector<double> losses;
  if (r.resume && fs::exists(ckpt)) {
    torch::serialize::InputArchive a, m, o;
    a.load_from(ckpt.string());
    a.read("model", m);
    a.read("optimizer", o);
    net->load(m);
    optimizer.load(o);
    torch::Tensor e, l;
    a.read("epoch", e);
    a.read("losses", l);
    first = static_cast<int>(e.item<int64_t>());
    for (int64_t k = 0; k < l.numel(); ++k) losses.push_back(l[k].item<double>());
    std::fprintf(stderr, "train hlm: imitator: resumed at epoch %d of %d\n", first, p.imitator_epochs);
  }
  const auto t0 = learn::Clock::now();
  const size_t batch = static_cast<size_t>(p.imitator_batch);
  for (int e = first; e < p.imitator_epochs; ++e) {
    std::mt19937_64 rng(mixSeed(r.seed * 1000003ULL + static_cast<uint64_t>(e)));  // per epoch: no state to keep
    const std::vector<size_t> order = sampleOrder(fit_rows.size(), &rng);
    double sum = 0.0;
    size_t steps = 0;
    for (const std::vector<size_t>& bi : splitBatches(order, batch)) {
      const torch::Tensor idx = torch::tensor(std::vector<int64_t>(bi.begin(), bi.end()), torch::kLong);
      const torch::Tensor loss = torch::mse_loss(net->forward(Xf.index_select(0, idx)), Yf.index_select(0, idx));
      optimizer.zero_grad();
      loss.backward();
      optimizer.step();
      sum += loss.item<double>();
      ++steps;
    }
    losses.push_back(sum / static_cast<double>(std::max<size_t>(steps, 1)));
    torch::serialize::OutputArchive a, m, o;
    net->save(m);
    optimizer.save(o);
    a.write("model", m);
    a.write("optimizer", o);
    a.write("epoch", torch::tensor(static_cast<int64_t>(e + 1)));
    a.write("losses", torch::tensor(losses));
    a.save_to(ckpt.string() + ".tmp");
    fs::rename(ckpt.string() + ".tmp", ckpt);
    learn::stageProgress("train hlm: imitator epochs", static_cast<size_t>(e + 1), static_cast<size_t>(p.imitator_epochs), t0);
  }
  learn::saveModule(*net, out / "imitator.pt");
  torch::NoGradGuard no_grad;
  net->eval();
  auto r2of = [&](const torch::Tensor& x, const torch::Tensor& y) {
    const torch::Tensor pred = net->forward(x);
    const double res = (pred - y).pow(2).sum().item<double>();
    const double tot = (y - y.mean(0, true)).pow(2).sum().item<double>();
    return tot > 0 ? 1.0 - res / tot : 0.0;
  };
  *r2 = held_rows.empty() ? 0.0 : r2of(Xh, Yh);
  return {{"epochs", p.imitator_epochs},
          {"batch", p.imitator_batch},
          {"fit_points", fit_rows.size()},
          {"held_out_points", held_rows.size()},
          {"r2_held_out", *r2},
          {"r2_fit", r2of(Xf, Yf)},
          {"final_mse", losses.empty() ? 0.0 : losses.back()},
          {"seconds", learn::secondsSince(t0)}};
}

/// H's sigma for the model, chosen on the training trajectories: the value
/// (of `sigmas`) whose map best ranks each step by its revisits, i.e.
/// Spearman's rho between the map value at the step's predicted location
/// before it is added and the earlier frames within 1 m (viz mpm's figure,
/// there on held-out homes); and the rendering's saturation at that sigma.
/// Rows are the training decisions, in set order.
nlohmann::json calibrateMpmSigma(const demos::DemoFrames& data, const std::vector<size_t>& rows,
                                 const std::vector<float>& xy, MemoryProxyMapConfig* config) {
  const auto t0 = learn::Clock::now();
  const std::vector<double> sigmas = {8, 16, 24, 32, 48, 64, 96};
  std::vector<double> revisits;
  std::vector<std::vector<double>> values(sigmas.size());
  size_t trajectories = 0;
  for (size_t begin = 0; begin < rows.size();) {
    const demos::Trajectory* t = &data.trajectoryOf(rows[begin]);
    size_t end = begin;
    while (end < rows.size() && &data.trajectoryOf(rows[end]) == t) ++end;
    ++trajectories;
    for (size_t k = begin; k < end; ++k) {
      int near = 0;
      for (size_t e = begin; e < k; ++e)
        near += (data.decision(rows[e]).pose.position - data.decision(rows[k]).pose.position).norm() <= 1.0f;
      revisits.push_back(near);
    }
    parallelFor(sigmas.size(), 0, [&](size_t s) {
      MemoryProxyMapConfig c = *config;
      c.variant = MpmVariant::Heat;
      c.sigma_px = sigmas[s];
      MemoryProxyMap map(c);
      for (size_t k = begin; k < end; ++k) {
        const Eigen::Vector2f q(xy[2 * k], xy[2 * k + 1]);
        values[s].push_back(map.value(q));
        map.add(q);
      }
    });
    begin = end;
  }
  nlohmann::json sweep = nlohmann::json::array();
  size_t best = 0;
  std::vector<double> rho(sigmas.size());
  for (size_t s = 0; s < sigmas.size(); ++s) {
    rho[s] = spearman(values[s], revisits);
    if (rho[s] > rho[best]) best = s;
    sweep.push_back({{"sigma_px", sigmas[s]}, {"revisit_spearman", rho[s]}});
  }
  config->sigma_px = sigmas[best];
  // The rendering's saturation: the median value a step meets (where it
  // meets any) is drawn at 1 - exp(-ln 2) = 0.5, so WayNet's view neither
  // saturates nor stays dark at this sigma.
  std::vector<double> met;
  for (double v : values[best])
    if (v > 0.0) met.push_back(v);
  if (!met.empty()) {
    std::nth_element(met.begin(), met.begin() + static_cast<std::ptrdiff_t>(met.size() / 2), met.end());
    config->saturation = std::max(1e-3, met[met.size() / 2] / std::log(2.0));
  }
  return {{"on", "training trajectories (imitator of their features)"},
          {"trajectories", trajectories},
          {"steps", revisits.size()},
          {"revisit_meters", 1.0},
          {"sweep", sweep},
          {"sigma_px", sigmas[best]},
          {"saturation", config->saturation},
          {"seconds", learn::secondsSince(t0)}};
}

}  // namespace

std::vector<float> hlmFeatures(const demos::DemoFrames& data, const std::string& hlm_dir, int threads, int workers) {
  const fs::path path = fs::path(hlm_dir) / "features.f32";
  const size_t dim = kDimension;
  if (fs::exists(path) && fs::file_size(path) == data.size() * dim * sizeof(float))
    return learn::readFloats(path, data.size() * dim);
  const std::unique_ptr<learn::LatentEncoder> smog = learn::loadLatentEncoder(hlm_dir, "smog", threads);
  std::vector<float> features = learn::encodeAll(data, *smog, 128, workers, "train hlm: features");
  learn::writeFloats(path, features);
  return features;
}

HlmTrainResult trainHlm(const demos::DemoFrames& data, const HlmTrainRequest& r) {
  const HlmPreset& p = r.preset;
  if (r.cluster_of.size() != data.size())
    fail("train hlm: {} cluster ids for {} decisions", r.cluster_of.size(), data.size());
  learn::configureTorchThreads(r.threads > 0 ? r.threads : hardwareThreads());
  const fs::path out(r.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) fail("cannot create '{}': {}", r.out, ec.message());
  if (fs::exists(out / "model.json") && !r.resume)
    fail("'{}' already holds a trained HLM: pass --resume to reuse it, or pick another directory", r.out);
  HlmTrainResult result;
  const std::vector<char> train = trainMask(data, r.held_out_homes);
  std::vector<std::vector<size_t>> clusters = positiveClusters(r.cluster_of, train);
  if (clusters.empty()) fail("train hlm: no keypoint cluster holds two training frames: nothing to contrast");
  if (p.temporal_window > 0) {
    std::vector<size_t> trajectory_of(data.size());
    for (size_t i = 1; i < data.size(); ++i)  // a trajectory's decisions are consecutive
      trajectory_of[i] = trajectory_of[i - 1] + (&data.trajectoryOf(i) != &data.trajectoryOf(i - 1) ? 1 : 0);
    const std::vector<std::vector<size_t>> runs = temporalRuns(trajectory_of, train, p.temporal_window);
    std::fprintf(stderr, "train hlm: %zu keypoint clusters and %zu runs of %d decisions as positives\n", clusters.size(),
                 runs.size(), p.temporal_window);
    clusters.insert(clusters.end(), runs.begin(), runs.end());
  }

  // SMoG (and MoCo).
  result.stages["smog"] = trainContrastive(data, clusters, r, true, out / "smog");
  if (r.baselines) result.stages["moco"] = trainContrastive(data, clusters, r, false, out / "moco");
  // Each encoder's manifest (written on resume too, for directories trained before it existed).
  learn::writeLatentEncoderManifest((out / "smog").string(), hlmEncoderManifest(p, r.seed, true));
  if (fs::exists(out / "moco" / "encoder.pt"))
    learn::writeLatentEncoderManifest((out / "moco").string(), hlmEncoderManifest(p, r.seed, false));

  // Features of every decision.
  const auto t_features = learn::Clock::now();
  const size_t dim = kDimension;
  std::vector<float> features;
  if (!r.resume) fs::remove(out / "features.f32", ec);
  features = hlmFeatures(data, r.out, r.threads, r.render_workers);
  result.stages["features"] = {{"frames", data.size()}, {"dimension", dim}, {"seconds", learn::secondsSince(t_features)}};

  // Landmark Isomap of the training homes' features.
  std::vector<size_t> rows;
  for (size_t i = 0; i < data.size(); ++i)
    if (train[i]) rows.push_back(i);
  Eigen::MatrixXf x(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(dim));
  for (size_t k = 0; k < rows.size(); ++k)
    for (size_t d = 0; d < dim; ++d) x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(d)) = features[rows[k] * dim + d];
  const auto t_isomap = learn::Clock::now();
  std::fprintf(stderr, "train hlm: isomap of %zu points ...\n", rows.size());
  LandmarkIsomapConfig ic;
  ic.neighbours = p.isomap_neighbours;
  ic.landmarks = p.isomap_landmarks;
  ic.seed = r.seed;
  ic.threads = r.threads;
  const LandmarkIsomap iso = fitLandmarkIsomap(x, ic);
  result.stages["isomap"] = {{"points", rows.size()},
                             {"landmarks", iso.landmarks.size()},
                             {"neighbours", ic.neighbours},
                             {"components_before_joining", iso.components},
                             {"joining_edges", iso.joining_edges},
                             {"eigenvalues", {iso.eigenvalues(0), iso.eigenvalues(1)}},
                             {"seconds", learn::secondsSince(t_isomap)},
                             {"stage_seconds",
                              {{"knn", iso.seconds.knn},
                               {"joining", iso.seconds.joining},
                               {"landmarks", iso.seconds.landmarks},
                               {"mds", iso.seconds.mds},
                               {"placement", iso.seconds.placement}}}};
  std::vector<float> embedding(2 * rows.size());
  for (size_t k = 0; k < rows.size(); ++k)
    for (int d = 0; d < 2; ++d) embedding[2 * k + static_cast<size_t>(d)] = iso.embedding(static_cast<Eigen::Index>(k), d);
  learn::writeFloats(out / "isomap.f32", embedding);

  // The imitator, on the same points.
  std::vector<float> train_features(rows.size() * dim);
  for (size_t k = 0; k < rows.size(); ++k)
    std::copy_n(features.begin() + static_cast<std::ptrdiff_t>(rows[k] * dim), dim,
                train_features.begin() + static_cast<std::ptrdiff_t>(k * dim));
  // Every tenth training trajectory is held out of the imitator's fit: R^2 on
  // trajectories it never saw (their frames are in the isomap, whose
  // coordinates are the targets; new frames have no isomap coordinates).
  // With fewer than ten trajectories, the last one is.
  std::vector<char> held(rows.size(), 0);
  {
    std::vector<size_t> ordinal(rows.size());
    std::map<const demos::Trajectory*, size_t> seen;
    for (size_t k = 0; k < rows.size(); ++k)
      ordinal[k] = seen.emplace(&data.trajectoryOf(rows[k]), seen.size()).first->second;
    for (size_t k = 0; k < rows.size(); ++k)
      held[k] = seen.size() < 10 ? ordinal[k] + 1 == seen.size() && seen.size() > 1 : ordinal[k] % 10 == 9;
  }
  result.stages["imitator"] = fitImitator(train_features, iso.embedding, held, r, out, &result.imitator_r2);
  fs::remove(out / "imitator_checkpoint.pt", ec);

  // The memory proxy map's sigma, on the training trajectories.
  MemoryProxyMapConfig mpm;
  {
    std::vector<float> xy;
    loadIsomapImitator(out.string(), r.threads)->project(train_features.data(), rows.size(), xy);
    std::fprintf(stderr, "train hlm: mpm sigma ...\n");
    result.stages["mpm_calibration"] = calibrateMpmSigma(data, rows, xy, &mpm);
  }

  // The manifest, last.
  HlmManifest m;
  m.preset = p;
  m.seed = r.seed;
  m.feature_dimension = kDimension;
  m.smog_momentum = m.moco_momentum = kMomentum;
  m.smog_beta = kGroupBeta;
  m.smog_tau = kSmogTau;
  m.moco_tau = kMocoTau;
  m.moco_trained = r.baselines;
  m.imitator_layers = {kDimension, 256, 2};
  // The map's pixels per imitator unit and sizes: WayNet learns on maps drawn with them.
  m.mpm = mpm;
  m.deviations_from_paper =
      learn::deviationsFromPaper(hlmPresetJson(hlmPreset("paper")), hlmPresetJson(p), "preset").dump();
  const fs::path manifest = fs::path(r.demos_dir) / "manifest.json";
  m.demos = pathName(r.demos_dir);
  m.demos_manifest_fnv1a64 = fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none");
  m.decisions = data.size();
  m.train_decisions = rows.size();
  m.held_out_homes = r.held_out_homes;
  m.clusters = r.clusters_summary.dump();
  m.stages = result.stages.dump();
  m.imitator_r2 = result.imitator_r2;
  m.git_revision = r.provenance.value("git_revision", std::string("unknown"));
  m.provenance = r.provenance.dump();
  result.model_json = (out / "model.json").string();
  writeHlmManifest(result.model_json, m);
  return result;
}

}  // namespace navbench::feudalnav
