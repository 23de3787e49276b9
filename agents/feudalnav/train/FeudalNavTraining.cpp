// WayNet and the Cl worker trained on the demonstrations (FeudalNavTraining.h).
#include "agents/feudalnav/train/FeudalNavTraining.h"

#include "core/PortablePath.h"

#include "agents/DetWorker.h"
#include "agents/feudalnav/FeudalNavNets.h"
#include "agents/feudalnav/HlmManifest.h"
#include "agents/feudalnav/WayNetManifest.h"
#include "agents/feudalnav/train/ClickScores.h"
#include "agents/feudalnav/train/HlmTraining.h"
#include "learn/TorchIo.h"
#include "agents/feudalnav/WayNetView.h"
#include "core/Error.h"
#include "core/Protocol.h"
#include "core/FileHash.h"
#include "core/SeededRng.h"
#include "demos/Trajectory.h"
#include "learn/Trainer.h"
#include "learn/TorchThreads.h"
#include "core/ParallelFor.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

namespace navbench::feudalnav {

namespace fs = std::filesystem;

int workerClassOf(int action) {
  switch (static_cast<sim::Action>(action)) {
    case sim::Action::MoveForward: return 0;
    case sim::Action::TurnLeft: return 1;
    case sim::Action::TurnRight: return 2;
    default: return -1;
  }
}

namespace {

constexpr double kClickWidth = kProtocol.width, kClickHeight = kProtocol.height;  // the clicks' camera (core/Protocol.h)

/// Decisions whose home is (held) or is not (!held) in `homes`.
std::vector<size_t> decisionsIn(const demos::DemoFrames& data, const std::vector<std::string>& homes, bool held) {
  const std::set<std::string> set(homes.begin(), homes.end());
  std::vector<size_t> out;
  for (size_t i = 0; i < data.size(); ++i)
    if (static_cast<bool>(set.count(data.trajectoryOf(i).scene_id)) == held) out.push_back(i);
  return out;
}

/// previous[i]: the decision before i in its trajectory (i itself for the first).
std::vector<size_t> previousDecisions(const demos::DemoFrames& data) {
  std::vector<size_t> prev(data.size());
  for (size_t i = 0; i < data.size(); ++i)
    prev[i] = i > 0 && &data.trajectoryOf(i - 1) == &data.trajectoryOf(i) ? i - 1 : i;
  return prev;
}

/// `batch` with, for 3-frame inputs, each sample's two previous decisions
/// appended (samples, then their previous, then the ones before).
std::vector<size_t> withHistory(const std::vector<size_t>& batch, int frames, const std::vector<size_t>& prev) {
  std::vector<size_t> out(batch);
  std::vector<size_t> cur(batch);
  for (int f = 1; f < frames; ++f) {
    for (size_t& c : cur) c = prev[c];
    out.insert(out.end(), cur.begin(), cur.end());
  }
  return out;
}

/// The map view of every decision (H x W x 3 bytes each), the map of each
/// trajectory built along it from the HLM's features through its imitator.
std::vector<uint8_t> mapViews(const demos::DemoFrames& data, const WayNetTrainRequest& r) {
  const fs::path hlm(r.hlm_dir);
  const std::string hlm_json = (hlm / "model.json").string();
  const std::optional<MemoryProxyMapConfig> hlm_mpm = readHlmManifest(hlm_json).mpm;
  if (!hlm_mpm) fail("{}: missing field 'config.mpm' (the map WayNet learns on)", hlm_json);
  MemoryProxyMapConfig mc = *hlm_mpm;
  mc.variant = *r.map;
  // Encoded here when the HLM carries none (a copied, shipped one).
  const std::vector<float> features = hlmFeatures(data, r.hlm_dir, r.threads, r.render_workers);
  std::vector<float> xy;
  loadIsomapImitator(r.hlm_dir, r.threads)->project(features.data(), data.size(), xy);
  if (mc.variant == MpmVariant::Clusters && r.cluster_of.size() != data.size())
    fail("train waynet: the C map needs a cluster id per decision ({} given for {})", r.cluster_of.size(), data.size());
  const size_t view_bytes = static_cast<size_t>(r.preset.width) * static_cast<size_t>(r.preset.height) * 3;
  std::vector<uint8_t> views(data.size() * view_bytes);
  // Trajectories are contiguous in the set's order: one map per trajectory, on threads.
  std::vector<std::pair<size_t, size_t>> spans;
  for (size_t i = 0; i < data.size(); ++i)
    if (i == 0 || &data.trajectoryOf(i - 1) != &data.trajectoryOf(i))
      spans.push_back({i, i});
  for (size_t s = 0; s < spans.size(); ++s) spans[s].second = s + 1 < spans.size() ? spans[s + 1].first : data.size();
  const auto t0 = learn::Clock::now();
  std::atomic<size_t> done{0};
  std::mutex progress;
  parallelFor(spans.size(), r.threads > 0 ? r.threads : hardwareThreads(), [&](size_t s, int) {
    MemoryProxyMap map(mc);
    std::map<int, int> local;  // clusters.json id -> this trajectory's centre id
    cv::Mat crop, view;
    for (size_t i = spans[s].first; i < spans[s].second; ++i) {
      const Eigen::Vector2f q(xy[2 * i], xy[2 * i + 1]);
      int cluster = -1;
      if (mc.variant == MpmVariant::Clusters) {
        const int id = r.cluster_of[i];
        const auto it = local.find(id);
        cluster = id >= 0 && it != local.end() ? it->second : map.clusters();
        if (id >= 0 && it == local.end()) local[id] = cluster;
      }
      map.add(q, cluster);
      mapView(map, q, r.preset, crop, view);
      std::copy_n(view.ptr<uint8_t>(), view_bytes, views.begin() + static_cast<std::ptrdiff_t>(i * view_bytes));
    }
    const std::lock_guard<std::mutex> lock(progress);  // stageProgress keeps its own clock
    learn::stageProgress("train waynet: map views", done += 1, spans.size(), t0);
  });
  return views;
}

/// A WayNet batch's input tensor from rendered frames (samples first, then history).
torch::Tensor wayNetBatch(const ImageBatch& b, size_t samples, const WayNetTrainRequest& r,
                          const std::vector<uint8_t>& views, std::vector<float>& scratch) {
  const WayNetPreset& p = r.preset;
  const int channels = wayNetChannels(r.input), frames = wayNetFrames(r.input);
  const size_t plane = static_cast<size_t>(p.width) * static_cast<size_t>(p.height);
  scratch.resize(samples * static_cast<size_t>(channels) * plane);
  for (size_t k = 0; k < samples; ++k) {
    const float* f[3];
    for (int j = 0; j < frames; ++j) f[j] = b.rgbd.data() + (static_cast<size_t>(j) * samples + k) * 4 * plane;
    cv::Mat view;
    if (wayNetUsesMap(r.input))
      view = cv::Mat(p.height, p.width, CV_8UC3, const_cast<uint8_t*>(views.data()) + b.samples[k] * plane * 3);
    packWayNetInput(r.input, f, view, p.width, p.height, scratch.data() + k * static_cast<size_t>(channels) * plane);
  }
  return torch::from_blob(scratch.data(), {static_cast<int64_t>(samples), channels, p.height, p.width});
}

torch::Tensor clickTensor(const demos::DemoFrames& data, const std::vector<size_t>& samples, size_t count) {
  torch::Tensor y = torch::empty({static_cast<int64_t>(count), 2});
  auto a = y.accessor<float, 2>();
  for (size_t k = 0; k < count; ++k) {
    a[static_cast<int64_t>(k)][0] = static_cast<float>(data.decision(samples[k]).click.u / kClickWidth);
    a[static_cast<int64_t>(k)][1] = static_cast<float>(data.decision(samples[k]).click.v / kClickHeight);
  }
  return y;
}

std::string dataManifestHash(const std::string& demos_dir) {
  const fs::path manifest = fs::path(demos_dir) / "manifest.json";
  return fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none");
}

/// Figure 4: held-out frames with the expert's click (orange) and WayNet's
/// (blue); for a heatmap head, its cells' probabilities (rows x cols per
/// sample in `probs`) blended over the frame, scaled to each frame's most
/// probable cell (INFERNO).
void drawFigure4(const demos::DemoFrames& data, const std::vector<size_t>& samples, const torch::Tensor& pred,
                 const torch::Tensor& probs, int rows, int cols, const fs::path& path) {
  constexpr int kW = 320, kH = 240, kCols = 4;
  demos::FramePrefetcher loader(data, {samples}, kW, kH, 1);
  ImageBatch b;
  if (!loader.next(b)) return;
  const int n = static_cast<int>(samples.size()), sheet_rows = (n + kCols - 1) / kCols;
  cv::Mat sheet(sheet_rows * kH, kCols * kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const size_t plane = static_cast<size_t>(kW * kH);
  for (int k = 0; k < n; ++k) {
    cv::Mat tile(kH, kW, CV_8UC3);
    const float* f = b.rgbd.data() + static_cast<size_t>(k) * 4 * plane;
    for (size_t p = 0; p < plane; ++p)
      for (int c = 0; c < 3; ++c)  // RGB planes -> BGR pixels for imwrite
        tile.data[3 * p + static_cast<size_t>(2 - c)] =
            cv::saturate_cast<uint8_t>(f[static_cast<size_t>(c) * plane + p] * 255.0f);
    if (probs.defined()) {
      const torch::Tensor pk = probs[k].contiguous();
      cv::Mat cells(rows, cols, CV_32FC1, const_cast<float*>(pk.data_ptr<float>())), heat, colour;
      double peak = 0.0;
      cv::minMaxLoc(cells, nullptr, &peak);
      cv::resize(cells * (255.0 / std::max(peak, 1e-12)), heat, tile.size(), 0, 0, cv::INTER_LINEAR);
      heat.convertTo(heat, CV_8UC1);
      cv::applyColorMap(heat, colour, cv::COLORMAP_INFERNO);
      cv::addWeighted(tile, 0.55, colour, 0.45, 0.0, tile);
    }
    const auto& click = data.decision(samples[static_cast<size_t>(k)]).click;
    const cv::Point expert(static_cast<int>(click.u * kW / kClickWidth), static_cast<int>(click.v * kH / kClickHeight));
    const cv::Point predicted(static_cast<int>(pred[k][0].item<float>() * kW),
                              static_cast<int>(pred[k][1].item<float>() * kH));
    cv::circle(tile, expert, 7, cv::Scalar(0, 140, 255), 2, cv::LINE_AA);     // orange
    cv::circle(tile, predicted, 7, cv::Scalar(255, 90, 0), 2, cv::LINE_AA);   // blue
    cv::line(tile, expert, predicted, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
    tile.copyTo(sheet(cv::Rect((k % kCols) * kW, (k / kCols) * kH, kW, kH)));
  }
  cv::imwrite(path.string(), sheet);
}

// ---- What both tiers' runs share ----

/// model.json is written last, so with --resume its presence means the tier
/// finished: its figures are the result and nothing is retrained.
template <class Result, class ReadManifest>
bool finishedRun(const fs::path& out, bool resume, ReadManifest read, Result& result) {
  result.model_json = (out / "model.json").string();
  if (!(resume && fs::exists(result.model_json))) return false;
  result.figures = nlohmann::json::parse(read(result.model_json).figures);
  return true;
}

/// The model directory and torch's threads, for a run that trains.
void startRun(const fs::path& out, int threads) {
  fs::create_directories(out);
  learn::configureTorchThreads(threads > 0 ? threads : hardwareThreads());
}

/// The trainer settings both tiers set alike; the caller adds what must match
/// on resume (settings) and its epochs' batches (plan).
template <class Request, class Preset>
learn::TrainerConfig trainerConfig(const Request& r, const Preset& p, int width, int height, std::string label) {
  learn::TrainerConfig tc;
  tc.out = r.out;
  tc.epochs = p.epochs;
  tc.batch_size = p.batch;
  tc.width = width;
  tc.height = height;
  tc.render_workers = std::max(1, r.render_workers);
  tc.seed = r.seed;
  tc.resume = r.resume;
  tc.label = std::move(label);
  return tc;
}

/// One optimiser step on a batch's loss; a non-finite loss stops the run
/// (`what` names it in the error).
double optimiserStep(torch::optim::Optimizer& optimizer, const torch::Tensor& loss, const char* what) {
  optimizer.zero_grad();
  loss.backward();
  optimizer.step();
  const double l = loss.item<double>();
  if (!std::isfinite(l)) fail("{}: the loss is not finite ({})", what, l);
  return l;
}

/// The training curves for the figures: mean batch loss and held-out figure
/// per epoch, and the seconds over every session of the run.
struct Curves {
  std::vector<double> loss, held_out;
  double seconds = 0.0;
};

Curves curvesOf(const learn::Trainer& trainer) {
  Curves c;
  for (const auto& e : trainer.history()) {
    c.loss.push_back(e.loss);
    c.held_out.push_back(e.val_loss);
  }
  c.seconds = trainer.wallSeconds();
  return c;
}

/// The manifest fields both tiers share (the weights must be written).
template <class Request>
void fillTierManifest(TierManifest& m, const Request& r, std::string deviations, size_t train_decisions,
                      const nlohmann::ordered_json& figures) {
  m.weights_fnv1a64 = fileFnv1aHex((fs::path(r.out) / m.weights).string());
  m.seed = r.seed;
  m.deviations_from_paper = std::move(deviations);
  m.demos = pathName(r.demos_dir);
  m.demos_manifest_fnv1a64 = dataManifestHash(r.demos_dir);
  m.train_decisions = train_decisions;
  m.held_out_homes = r.held_out_homes;
  m.figures = figures.dump();
  m.git_revision = r.provenance.value("git_revision", std::string("unknown"));
  m.provenance = r.provenance.dump();
}

// ---- WayNet ----

void checkWayNetRequest(const WayNetTrainRequest& r) {
  if (wayNetUsesMap(r.input) != r.map.has_value())
    fail("train waynet: input {} {} a map, got mpm {}", wayNetInputName(r.input),
         wayNetUsesMap(r.input) ? "needs" : "takes no", mapChoiceName(r.map));
  if (!(r.preset.frame_fraction > 0.0 && r.preset.frame_fraction <= 1.0))
    fail("train waynet: frame_fraction must lie in (0, 1], got {}", r.preset.frame_fraction);
}

/// What a WayNet trains and is scored on, fixed before the model exists.
struct WayNetData {
  std::vector<uint8_t> views;  ///< mapViews(); empty for inputs without a map
  double views_seconds = 0.0;
  std::vector<size_t> train, held;
  std::vector<size_t> scored;  ///< the held-out decisions scored (heldOutSample)
  std::vector<size_t> prev;    ///< previousDecisions(), for the history frames
  int frames = 1;              ///< frames per sample: 3 for the 3-frame inputs
  size_t per_epoch = 0;        ///< training decisions drawn per epoch (frame_fraction)
};

/// At most 2,000 held-out decisions, a fixed sample in set order. Its own
/// generator (seed + 11), so it draws nothing from the trainer's.
std::vector<size_t> heldOutSample(const std::vector<size_t>& held, uint64_t seed) {
  if (held.size() <= 2000) return held;
  std::mt19937_64 rng(seed + 11);
  std::vector<size_t> order = sampleOrder(held.size(), &rng);
  order.resize(2000);
  std::sort(order.begin(), order.end());
  for (size_t& o : order) o = held[o];
  return order;
}

WayNetData wayNetData(const demos::DemoFrames& data, const WayNetTrainRequest& r) {
  WayNetData d;
  const auto t0 = learn::Clock::now();
  if (wayNetUsesMap(r.input)) d.views = mapViews(data, r);
  d.views_seconds = learn::secondsSince(t0);
  d.train = decisionsIn(data, r.held_out_homes, false);
  d.held = decisionsIn(data, r.held_out_homes, true);
  if (d.train.empty()) fail("train waynet: every home of '{}' is held out", r.demos_dir);
  d.prev = previousDecisions(data);
  d.frames = wayNetFrames(r.input);
  d.per_epoch =
      std::max<size_t>(1, static_cast<size_t>(std::lround(r.preset.frame_fraction * d.train.size())));
  d.scored = heldOutSample(d.held, r.seed);
  return d;
}

/// The plan draws a fresh per_epoch of the training decisions each epoch,
/// each batch followed by its samples' history (withHistory).
learn::TrainerConfig wayNetTrainerConfig(const demos::DemoFrames& data, const WayNetTrainRequest& r,
                                         const WayNetData& d) {
  const WayNetPreset& p = r.preset;
  learn::TrainerConfig tc = trainerConfig(r, p, p.width, p.height, "train " + fs::path(r.out).filename().string());
  tc.settings = {{"preset", wayNetPresetJson(p)}, {"input", wayNetInputName(r.input)}, {"mpm", mapChoiceName(r.map)},
                 {"seed", r.seed}, {"decisions", data.size()}};
  tc.plan = [&d, batch = p.batch](std::mt19937_64& rng) {
    std::vector<size_t> order = sampleOrder(d.train.size(), &rng);
    order.resize(d.per_epoch);
    for (size_t& o : order) o = d.train[o];
    std::vector<std::vector<size_t>> batches = splitBatches(order, static_cast<size_t>(batch));
    for (auto& b : batches) b = withHistory(b, d.frames, d.prev);
    return batches;
  };
  return tc;
}

/// The held-out decisions' clicks against the expert's: WayNet's, always
/// the centre, and each home's mean click over its scored decisions (a
/// constant that knows the home).
struct WayNetScore {
  ClickTally waynet, centre, home_mean;
};

/// Each scored home's mean expert click (640 x 480 pixels).
std::map<std::string, agents::Click> homeMeanClicks(const demos::DemoFrames& data, const std::vector<size_t>& scored) {
  std::map<std::string, std::pair<agents::Click, double>> sum;
  for (size_t i : scored) {
    auto& [c, n] = sum[data.trajectoryOf(i).scene_id];
    c.u += data.decision(i).click.u;
    c.v += data.decision(i).click.v;
    n += 1.0;
  }
  std::map<std::string, agents::Click> mean;
  for (const auto& [home, s] : sum) mean[home] = {s.first.u / s.second, s.first.v / s.second};
  return mean;
}

/// The held-out figures over d.scored (mean pixel error: NaN for none),
/// without gradient or random draws; `pred` gets the predictions (and, for
/// a heatmap head, `probs` the cells' probabilities), for Figure 4.
double wayNetHeldOutError(WayNet& net, const demos::DemoFrames& data, const WayNetTrainRequest& r,
                          const WayNetData& d, int render_workers, std::vector<float>& scratch, torch::Tensor& pred,
                          torch::Tensor& probs, WayNetScore& score) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<std::vector<size_t>> batches = splitBatches(d.scored, 64);
  for (auto& b : batches) b = withHistory(b, d.frames, d.prev);
  demos::FramePrefetcher loader(data, batches, r.preset.width, r.preset.height, render_workers);
  const std::map<std::string, agents::Click> home_mean = homeMeanClicks(data, d.scored);
  const agents::Click centre{kClickWidth / 2, kClickHeight / 2};
  const size_t plane = static_cast<size_t>(r.preset.width) * static_cast<size_t>(r.preset.height);
  score = {};
  ImageBatch b;
  std::vector<torch::Tensor> preds, cell_probs;
  while (loader.next(b)) {
    const size_t n = b.count() / static_cast<size_t>(d.frames);
    const torch::Tensor logits = net->logits(wayNetBatch(b, n, r, d.views, scratch));
    const torch::Tensor batch_pred = net->waypoints(logits).contiguous();
    for (size_t k = 0; k < n; ++k) {
      const auto& truth = data.decision(b.samples[k]).click;
      const agents::Click expert{truth.u, truth.v};
      const cv::Mat depth(r.preset.height, r.preset.width, CV_32FC1, b.rgbd.data() + (4 * k + 3) * plane);
      const float* q = batch_pred.data_ptr<float>() + 2 * k;
      score.waynet.add({q[0] * kClickWidth, q[1] * kClickHeight}, expert, depth);
      score.centre.add(centre, expert, depth);
      score.home_mean.add(home_mean.at(data.trajectoryOf(b.samples[k]).scene_id), expert, depth);
    }
    preds.push_back(batch_pred);
    if (net->heatmap()) cell_probs.push_back(torch::softmax(logits, 1));
  }
  net->train();
  pred = preds.empty() ? torch::Tensor() : torch::cat(preds);
  probs = cell_probs.empty() ? torch::Tensor() : torch::cat(cell_probs);
  return score.waynet.meanPixelError();
}

/// What training a WayNet leaves for its figures.
struct WayNetFit {
  double pixel_error = std::nan("");  ///< the final held-out score; NaN without held-out homes
  torch::Tensor pred, probs;          ///< that score's predictions of d.scored (probs: heatmap heads)
  WayNetScore score;                  ///< that score's tallies
  Curves curves;
};

/// Seeds torch before building the net (learn/Trainer.h), trains the epochs
/// left after the newest checkpoint, scoring held out after each, writes
/// waynet.pt and scores the final net once more.
WayNetFit fitWayNet(const demos::DemoFrames& data, const WayNetTrainRequest& r, const WayNetData& d) {
  torch::manual_seed(r.seed);
  WayNet net(r.input, r.preset);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(r.preset.lr));
  const learn::TrainerConfig tc = wayNetTrainerConfig(data, r, d);
  learn::Trainer trainer(tc, *net, optimizer);
  trainer.restore();
  std::vector<float> scratch;  // the batches' input, shared by training and scoring
  WayNetFit fit;
  auto score = [&]() {
    return wayNetHeldOutError(net, data, r, d, tc.render_workers, scratch, fit.pred, fit.probs, fit.score);
  };
  trainer.fit(
      data,
      [&](const ImageBatch& b) {
        const size_t n = b.count() / static_cast<size_t>(d.frames);
        const torch::Tensor loss =
            net->loss(net->logits(wayNetBatch(b, n, r, d.views, scratch)), clickTensor(data, b.samples, n));
        return optimiserStep(optimizer, loss, "train waynet");
      },
      d.held.empty() ? learn::Trainer::Validate{} : learn::Trainer::Validate(score));
  learn::saveModule(*net, fs::path(r.out) / "waynet.pt");
  fit.pixel_error = d.held.empty() ? std::nan("") : score();
  fit.curves = curvesOf(trainer);
  return fit;
}

/// The held-out figures beside the centre-click, training-mean-click and
/// per-home mean-click baselines, and the curves (in model.json's key order;
/// the keys of models trained before the agreement figures come first).
nlohmann::ordered_json wayNetFigures(const demos::DemoFrames& data, const WayNetData& d, const WayNetFit& fit) {
  double mean_u = 0.0, mean_v = 0.0;
  for (size_t i : d.train) {
    mean_u += data.decision(i).click.u;
    mean_v += data.decision(i).click.v;
  }
  mean_u /= static_cast<double>(d.train.size());
  mean_v /= static_cast<double>(d.train.size());
  double mean_click = 0.0;
  for (size_t i : d.scored) {
    const auto& c = data.decision(i).click;
    mean_click += std::hypot(c.u - mean_u, c.v - mean_v);
  }
  const double scored = static_cast<double>(d.scored.size());
  const WayNetScore& s = fit.score;
  nlohmann::ordered_json figures;
  figures["held_out_decisions_scored"] = d.scored.size();
  figures["pixel_error_640x480"] = fit.pixel_error;
  figures["centre_click_pixel_error"] = s.centre.meanPixelError();
  figures["mean_click_pixel_error"] = d.scored.empty() ? std::nan("") : mean_click / scored;
  figures["home_mean_click_pixel_error"] = s.home_mean.meanPixelError();
  figures["within_48px"] = s.waynet.withinFraction();
  figures["centre_click_within_48px"] = s.centre.withinFraction();
  figures["home_mean_click_within_48px"] = s.home_mean.withinFraction();
  figures["action_agreement"] = s.waynet.actionAgreement();
  figures["centre_click_action_agreement"] = s.centre.actionAgreement();
  figures["home_mean_click_action_agreement"] = s.home_mean.actionAgreement();
  figures["loss_per_epoch"] = fit.curves.loss;
  figures["held_out_pixel_error_per_epoch"] = fit.curves.held_out;
  figures["map_views_seconds"] = d.views_seconds;
  figures["training_seconds"] = fit.curves.seconds;
  return figures;
}

/// Figure 4 on 8 scored decisions spread evenly over the set (none without
/// held-out predictions).
void drawFigure4Sample(const demos::DemoFrames& data, const WayNetData& d, const WayNetFit& fit,
                       const WayNetPreset& preset, const fs::path& path) {
  if (d.scored.empty() || !fit.pred.defined()) return;
  std::vector<size_t> sample;
  for (size_t k = 0; k < 8 && k < d.scored.size(); ++k) sample.push_back(k * (d.scored.size() / 8));
  const torch::Tensor index = torch::tensor(std::vector<int64_t>(sample.begin(), sample.end()));
  const torch::Tensor probs = fit.probs.defined() ? fit.probs.index_select(0, index) : torch::Tensor();
  for (size_t& s : sample) s = d.scored[s];
  drawFigure4(data, sample, fit.pred.index_select(0, index), probs, preset.grid_rows, preset.grid_cols, path);
}

void writeWayNetModelJson(const WayNetTrainRequest& r, const WayNetData& d, const nlohmann::ordered_json& figures) {
  const WayNetPreset& p = r.preset;
  WayNetManifest m;
  nlohmann::json deviations = learn::deviationsFromPaper(wayNetPresetJson(wayNetPreset("paper")), wayNetPresetJson(p), "name");
  if (p.head != "regression") deviations["head"] = {{"paper", "regression"}, {"here", p.head}};
  fillTierManifest(m, r, deviations.dump(), d.train.size(), figures);
  m.preset = p;
  if (p.head == "heatmap") {
    m.output = fmt::format("logits over {} x {} cells of the 640 x 480 image (row-major); argmax, then a soft-argmax "
                           "over the 3 x 3 cells around it",
                           p.grid_rows, p.grid_cols);
    m.loss = fmt::format("cross-entropy against a Gaussian of {} cells at the click", p.sigma_cells);
  }
  m.input = r.input;
  m.map = r.map;
  m.channels = wayNetChannels(r.input);
  m.hlm = fs::absolute(r.hlm_dir).lexically_relative(fs::absolute(r.out)).string();  // "../hlm": no machine path
  m.decisions_per_epoch = d.per_epoch;
  writeWayNetManifest((fs::path(r.out) / "model.json").string(), m);
}

// ---- The Cl worker ----

int workerLabel(const demos::DemoFrames& data, size_t i) {
  return workerClassOf(static_cast<int>(data.decision(i).actions[0]));
}

/// The decisions of `from` the worker learns from: those whose first action
/// is forward, left or right.
std::vector<size_t> labelledDecisions(const demos::DemoFrames& data, const std::vector<size_t>& from) {
  std::vector<size_t> keep;
  for (size_t i : from)
    if (data.decision(i).actions.count > 0 && workerLabel(data, i) >= 0)
      keep.push_back(i);
  return keep;
}

/// What the worker trains and is scored on, and its loss's class weights.
struct WorkerData {
  std::vector<size_t> train, held;
  std::array<double, kWorkerClasses> counts{};  ///< training decisions per class
  std::vector<float> weights;                   ///< per class
};

WorkerData workerData(const demos::DemoFrames& data, const WorkerTrainRequest& r) {
  WorkerData d;
  d.train = labelledDecisions(data, decisionsIn(data, r.held_out_homes, false));
  d.held = labelledDecisions(data, decisionsIn(data, r.held_out_homes, true));
  if (d.train.empty()) fail("train worker: no training decision has an action");
  for (size_t i : d.train) d.counts[static_cast<size_t>(workerLabel(data, i))] += 1.0;
  d.weights.resize(kWorkerClasses);
  for (int c = 0; c < kWorkerClasses; ++c)  // n / (classes * n_c); an absent class weighs 0
    d.weights[static_cast<size_t>(c)] = d.counts[static_cast<size_t>(c)] > 0
        ? static_cast<float>(static_cast<double>(d.train.size()) / (kWorkerClasses * d.counts[static_cast<size_t>(c)]))
        : 0.0f;
  return d;
}

/// A batch's worker inputs: (depth window, expert click as the waypoint,
/// class label) tensors that view this object's buffers until the next call.
class WorkerInputs {
 public:
  WorkerInputs(const demos::DemoFrames& data, const WorkerTrainRequest& r)
      : data_(data), r_(r), depth_size_(static_cast<size_t>(r.preset.depth_width * r.preset.depth_height)),
        plane_(static_cast<size_t>(r.frame_width * r.frame_height)) {}

  std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> operator()(const ImageBatch& b) {
    depth_.resize(b.count() * depth_size_);
    target_.resize(2 * b.count());
    labels_.resize(b.count());
    for (size_t k = 0; k < b.count(); ++k) {
      packWorkerDepth(b.rgbd.data() + (4 * k + 3) * plane_, r_.frame_width, r_.frame_height, r_.preset,
                      depth_.data() + k * depth_size_);
      target_[2 * k] = static_cast<float>(data_.decision(b.samples[k]).click.u / kClickWidth);
      target_[2 * k + 1] = static_cast<float>(data_.decision(b.samples[k]).click.v / kClickHeight);
      labels_[k] = workerLabel(data_, b.samples[k]);
    }
    const auto n = static_cast<int64_t>(b.count());
    return std::make_tuple(torch::from_blob(depth_.data(), {n, static_cast<int64_t>(depth_size_)}),
                           torch::from_blob(target_.data(), {n, 2}),
                           torch::from_blob(labels_.data(), {n}, torch::kLong));
  }

 private:
  const demos::DemoFrames& data_;
  const WorkerTrainRequest& r_;
  const size_t depth_size_, plane_;
  std::vector<float> depth_, target_;
  std::vector<int64_t> labels_;
};

/// Held-out decisions and those predicted right, per class.
struct ClassTally {
  std::array<double, kWorkerClasses> correct{}, total{};
};

/// The held-out accuracy over all classes (NaN for none), without gradient;
/// `tally` gets the per-class counts.
double workerHeldOutAccuracy(WorkerNet& net, const demos::DemoFrames& data, const WorkerTrainRequest& r,
                             const std::vector<size_t>& held, int render_workers, WorkerInputs& inputs,
                             ClassTally& tally) {
  torch::NoGradGuard no_grad;
  tally.correct.fill(0.0);
  tally.total.fill(0.0);
  demos::FramePrefetcher loader(data, splitBatches(held, 256), r.frame_width, r.frame_height, render_workers);
  ImageBatch b;
  while (loader.next(b)) {
    const auto [d, w, y] = inputs(b);
    const torch::Tensor pred = net->forward(d, w).argmax(1);
    for (size_t k = 0; k < b.count(); ++k) {
      const auto c = static_cast<size_t>(y[static_cast<int64_t>(k)].item<int64_t>());
      tally.total[c] += 1.0;
      tally.correct[c] += pred[static_cast<int64_t>(k)].item<int64_t>() == static_cast<int64_t>(c) ? 1.0 : 0.0;
    }
  }
  double all = 0.0, n = 0.0;
  for (int c = 0; c < kWorkerClasses; ++c) {
    all += tally.correct[static_cast<size_t>(c)];
    n += tally.total[static_cast<size_t>(c)];
  }
  return n > 0 ? all / n : std::nan("");
}

/// What training the worker leaves for its figures.
struct WorkerFit {
  double accuracy = std::nan("");  ///< the final held-out score; NaN without held-out homes
  ClassTally tally;                ///< the last score's counts
  Curves curves;
};

/// Seeds torch before building the net (learn/Trainer.h), trains the epochs
/// left after the newest checkpoint on every training decision once per
/// epoch, scoring held out after each, writes worker.pt and scores the final
/// net once more.
WorkerFit fitWorker(const demos::DemoFrames& data, const WorkerTrainRequest& r, const WorkerData& d) {
  const WorkerPreset& p = r.preset;
  const torch::Tensor class_weights = torch::tensor(d.weights);
  torch::manual_seed(r.seed);
  WorkerNet net(p);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(p.lr));
  learn::TrainerConfig tc = trainerConfig(r, p, r.frame_width, r.frame_height, "train worker-cl");
  tc.settings = {{"preset", workerPresetJson(p)}, {"frame", {r.frame_width, r.frame_height}}, {"seed", r.seed},
                 {"decisions", data.size()}};
  tc.plan = [&d, batch = p.batch](std::mt19937_64& rng) {
    std::vector<size_t> order = sampleOrder(d.train.size(), &rng);
    for (size_t& o : order) o = d.train[o];
    return splitBatches(order, static_cast<size_t>(batch));
  };
  learn::Trainer trainer(tc, *net, optimizer);
  trainer.restore();
  WorkerInputs inputs(data, r);
  WorkerFit fit;
  auto score = [&]() { return workerHeldOutAccuracy(net, data, r, d.held, tc.render_workers, inputs, fit.tally); };
  trainer.fit(
      data,
      [&](const ImageBatch& b) {
        const auto [depth, waypoint, y] = inputs(b);
        const torch::Tensor loss = torch::nn::functional::cross_entropy(
            net->forward(depth, waypoint), y, torch::nn::functional::CrossEntropyFuncOptions().weight(class_weights));
        return optimiserStep(optimizer, loss, "train worker");
      },
      d.held.empty() ? learn::Trainer::Validate{} : learn::Trainer::Validate(score));
  learn::saveModule(*net, fs::path(r.out) / "worker.pt");
  fit.accuracy = d.held.empty() ? std::nan("") : score();
  fit.curves = curvesOf(trainer);
  return fit;
}

/// The held-out accuracy, overall and per class, the class counts and
/// weights, and the curves (in model.json's key order).
nlohmann::ordered_json workerFigures(const WorkerData& d, const WorkerFit& fit) {
  nlohmann::ordered_json figures;
  figures["held_out_decisions"] = d.held.size();
  figures["held_out_accuracy"] = fit.accuracy;
  static const char* kNames[kWorkerClasses] = {"forward", "left", "right"};
  for (int c = 0; c < kWorkerClasses; ++c) {
    const auto k = static_cast<size_t>(c);
    figures["held_out_accuracy_per_class"][kNames[c]] =
        fit.tally.total[k] > 0 ? fit.tally.correct[k] / fit.tally.total[k] : std::nan("");
    figures["train_class_counts"][kNames[c]] = d.counts[k];
    figures["class_weights"][kNames[c]] = d.weights[k];
  }
  figures["loss_per_epoch"] = fit.curves.loss;
  figures["held_out_accuracy_per_epoch"] = fit.curves.held_out;
  figures["training_seconds"] = fit.curves.seconds;
  return figures;
}

void writeWorkerModelJson(const WorkerTrainRequest& r, const WorkerData& d, const nlohmann::ordered_json& figures) {
  const WorkerPreset& p = r.preset;
  WorkerManifest m;
  fillTierManifest(m, r,
                   learn::deviationsFromPaper(workerPresetJson(workerPreset("paper")), workerPresetJson(p), "name").dump(),
                   d.train.size(), figures);
  m.preset = p;
  m.frame_width = r.frame_width;
  m.frame_height = r.frame_height;
  writeWorkerManifest((fs::path(r.out) / "model.json").string(), m);
}

}  // namespace

WayNetTrainResult trainWayNet(const demos::DemoFrames& data, const WayNetTrainRequest& r) {
  checkWayNetRequest(r);
  const fs::path out(r.out);
  WayNetTrainResult result;
  if (finishedRun(out, r.resume, readWayNetManifest, result)) return result;
  startRun(out, r.threads);
  const WayNetData d = wayNetData(data, r);
  const WayNetFit fit = fitWayNet(data, r, d);
  const nlohmann::ordered_json figures = wayNetFigures(data, d, fit);
  drawFigure4Sample(data, d, fit, r.preset, out / "figure4.png");
  writeWayNetModelJson(r, d, figures);  // last: its presence marks the WayNet trained
  result.figures = figures;
  return result;
}

WorkerTrainResult trainWorker(const demos::DemoFrames& data, const WorkerTrainRequest& r) {
  const fs::path out(r.out);
  WorkerTrainResult result;
  if (finishedRun(out, r.resume, readWorkerManifest, result)) return result;
  startRun(out, r.threads);
  const WorkerData d = workerData(data, r);
  const WorkerFit fit = fitWorker(data, r, d);
  const nlohmann::ordered_json figures = workerFigures(d, fit);
  writeWorkerModelJson(r, d, figures);  // last: its presence marks the worker trained
  result.figures = figures;
  return result;
}

}  // namespace navbench::feudalnav
