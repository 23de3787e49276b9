// WayNet and the Cl worker trained on the demonstrations (FeudalNavTraining.h).
#include "agents/feudalnav/train/FeudalNavTraining.h"

#include "core/PortablePath.h"

#include "agents/DetWorker.h"
#include "agents/feudalnav/FeudalNavNets.h"
#include "agents/feudalnav/HlmManifest.h"
#include "agents/feudalnav/WayNetManifest.h"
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
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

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
  const std::vector<float> features = learn::readFloats(hlm / "features.f32", data.size() * 128);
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

/// Mean pixel distance at 640x480 between `pred` (N x 2 fractions) and the clicks.
double pixelErrorSum(const torch::Tensor& pred, const torch::Tensor& y) {
  const torch::Tensor d = (pred - y) * torch::tensor({static_cast<float>(kClickWidth), static_cast<float>(kClickHeight)});
  return d.pow(2).sum(1).sqrt().sum().item<double>();
}

std::string dataManifestHash(const std::string& demos_dir) {
  const fs::path manifest = fs::path(demos_dir) / "manifest.json";
  return fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none");
}

/// Figure 4: held-out frames with the expert's click (orange) and WayNet's (blue).
void drawFigure4(const demos::DemoFrames& data, const std::vector<size_t>& samples, const torch::Tensor& pred,
                 const fs::path& path) {
  constexpr int kW = 320, kH = 240, kCols = 4;
  demos::FramePrefetcher loader(data, {samples}, kW, kH, 1);
  ImageBatch b;
  if (!loader.next(b)) return;
  const int n = static_cast<int>(samples.size()), rows = (n + kCols - 1) / kCols;
  cv::Mat sheet(rows * kH, kCols * kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const size_t plane = static_cast<size_t>(kW * kH);
  for (int k = 0; k < n; ++k) {
    cv::Mat tile(kH, kW, CV_8UC3);
    const float* f = b.rgbd.data() + static_cast<size_t>(k) * 4 * plane;
    for (size_t p = 0; p < plane; ++p)
      for (int c = 0; c < 3; ++c)  // RGB planes -> BGR pixels for imwrite
        tile.data[3 * p + static_cast<size_t>(2 - c)] =
            cv::saturate_cast<uint8_t>(f[static_cast<size_t>(c) * plane + p] * 255.0f);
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

}  // namespace

WayNetTrainResult trainWayNet(const demos::DemoFrames& data, const WayNetTrainRequest& r) {
  const WayNetPreset& p = r.preset;
  if (wayNetUsesMap(r.input) != r.map.has_value())
    fail("train waynet: input {} {} a map, got mpm {}", wayNetInputName(r.input),
         wayNetUsesMap(r.input) ? "needs" : "takes no", mapChoiceName(r.map));
  if (!(p.frame_fraction > 0.0 && p.frame_fraction <= 1.0))
    fail("train waynet: frame_fraction must lie in (0, 1], got {}", p.frame_fraction);
  const fs::path out(r.out);
  WayNetTrainResult result;
  result.model_json = (out / "model.json").string();
  if (r.resume && fs::exists(result.model_json)) {
    result.figures = nlohmann::json::parse(readWayNetManifest(result.model_json).figures);
    return result;
  }
  fs::create_directories(out);
  learn::configureTorchThreads(r.threads > 0 ? r.threads : hardwareThreads());
  const auto t0 = learn::Clock::now();
  const std::vector<uint8_t> views = wayNetUsesMap(r.input) ? mapViews(data, r) : std::vector<uint8_t>{};
  const double views_seconds = learn::secondsSince(t0);
  const std::vector<size_t> train = decisionsIn(data, r.held_out_homes, false);
  const std::vector<size_t> held = decisionsIn(data, r.held_out_homes, true);
  if (train.empty()) fail("train waynet: every home of '{}' is held out", r.demos_dir);
  const std::vector<size_t> prev = previousDecisions(data);
  const int frames = wayNetFrames(r.input);

  torch::manual_seed(r.seed);
  WayNet net(r.input, p);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(p.lr));
  learn::TrainerConfig tc;
  tc.out = r.out;
  tc.epochs = p.epochs;
  tc.batch_size = p.batch;
  tc.width = p.width;
  tc.height = p.height;
  tc.render_workers = std::max(1, r.render_workers);
  tc.seed = r.seed;
  tc.resume = r.resume;
  tc.label = "train " + out.filename().string();
  tc.settings = {{"preset", wayNetPresetJson(p)}, {"input", wayNetInputName(r.input)}, {"mpm", mapChoiceName(r.map)},
                 {"seed", r.seed}, {"decisions", data.size()}};
  const size_t per_epoch = std::max<size_t>(1, static_cast<size_t>(std::lround(p.frame_fraction * train.size())));
  tc.plan = [&](std::mt19937_64& rng) {
    std::vector<size_t> order = sampleOrder(train.size(), &rng);
    order.resize(per_epoch);
    for (size_t& o : order) o = train[o];
    std::vector<std::vector<size_t>> batches = splitBatches(order, static_cast<size_t>(p.batch));
    for (auto& b : batches) b = withHistory(b, frames, prev);
    return batches;
  };
  learn::Trainer trainer(tc, *net, optimizer);
  trainer.restore();
  std::vector<float> scratch;
  const size_t factor = static_cast<size_t>(frames);

  // Held-out pixel error (at most 2,000 decisions, a fixed sample).
  std::vector<size_t> scored = held;
  if (scored.size() > 2000) {
    std::mt19937_64 rng(r.seed + 11);
    std::vector<size_t> order = sampleOrder(scored.size(), &rng);
    order.resize(2000);
    std::sort(order.begin(), order.end());
    for (size_t& o : order) o = held[o];
    scored = order;
  }
  torch::Tensor last_pred;
  auto score = [&]() {
    torch::NoGradGuard no_grad;
    net->eval();
    std::vector<std::vector<size_t>> batches = splitBatches(scored, 64);
    for (auto& b : batches) b = withHistory(b, frames, prev);
    demos::FramePrefetcher loader(data, batches, p.width, p.height, tc.render_workers);
    ImageBatch b;
    double sum = 0.0;
    std::vector<torch::Tensor> preds;
    while (loader.next(b)) {
      const size_t n = b.count() / factor;
      const torch::Tensor pred = net->forward(wayNetBatch(b, n, r, views, scratch));
      sum += pixelErrorSum(pred, clickTensor(data, b.samples, n));
      preds.push_back(pred);
    }
    net->train();
    last_pred = preds.empty() ? torch::Tensor() : torch::cat(preds);
    return scored.empty() ? std::nan("") : sum / static_cast<double>(scored.size());
  };
  trainer.fit(
      data,
      [&](const ImageBatch& b) {
        const size_t n = b.count() / factor;
        const torch::Tensor loss = torch::mse_loss(net->forward(wayNetBatch(b, n, r, views, scratch)),
                                                   clickTensor(data, b.samples, n));
        optimizer.zero_grad();
        loss.backward();
        optimizer.step();
        const double l = loss.item<double>();
        if (!std::isfinite(l)) fail("train waynet: the loss is not finite ({})", l);
        return l;
      },
      held.empty() ? learn::Trainer::Validate{} : learn::Trainer::Validate(score));
  learn::saveModule(*net, out / "waynet.pt");

  // Figures: the held-out pixel error against always clicking the centre
  // and against the training set's mean click.
  double centre = 0.0, mean_u = 0.0, mean_v = 0.0;
  for (size_t i : train) {
    mean_u += data.decision(i).click.u;
    mean_v += data.decision(i).click.v;
  }
  mean_u /= static_cast<double>(train.size());
  mean_v /= static_cast<double>(train.size());
  double mean_click = 0.0;
  for (size_t i : scored) {
    const auto& c = data.decision(i).click;
    centre += std::hypot(c.u - kClickWidth / 2, c.v - kClickHeight / 2);
    mean_click += std::hypot(c.u - mean_u, c.v - mean_v);
  }
  const double err = held.empty() ? std::nan("") : score();
  nlohmann::ordered_json figures;
  figures["held_out_decisions_scored"] = scored.size();
  figures["pixel_error_640x480"] = err;
  figures["centre_click_pixel_error"] = scored.empty() ? std::nan("") : centre / static_cast<double>(scored.size());
  figures["mean_click_pixel_error"] = scored.empty() ? std::nan("") : mean_click / static_cast<double>(scored.size());
  std::vector<double> losses, val;
  for (const auto& e : trainer.history()) {
    losses.push_back(e.loss);
    val.push_back(e.val_loss);
  }
  figures["loss_per_epoch"] = losses;
  figures["held_out_pixel_error_per_epoch"] = val;
  figures["map_views_seconds"] = views_seconds;
  figures["training_seconds"] = trainer.wallSeconds();
  if (!scored.empty() && last_pred.defined()) {
    std::vector<size_t> sample;
    for (size_t k = 0; k < 8 && k < scored.size(); ++k) sample.push_back(k * (scored.size() / 8));
    torch::Tensor picked = last_pred.index_select(0, torch::tensor(std::vector<int64_t>(sample.begin(), sample.end())));
    for (size_t& s : sample) s = scored[s];
    drawFigure4(data, sample, picked, out / "figure4.png");
  }

  WayNetManifest m;
  m.weights_fnv1a64 = fileFnv1aHex((out / m.weights).string());
  m.preset = p;
  m.input = r.input;
  m.map = r.map;
  m.channels = wayNetChannels(r.input);
  m.seed = r.seed;
  m.deviations_from_paper =
      learn::deviationsFromPaper(wayNetPresetJson(wayNetPreset("paper")), wayNetPresetJson(p), "name").dump();
  m.demos = pathName(r.demos_dir);
  m.demos_manifest_fnv1a64 = dataManifestHash(r.demos_dir);
  m.hlm = fs::absolute(r.hlm_dir).string();
  m.train_decisions = train.size();
  m.decisions_per_epoch = per_epoch;
  m.held_out_homes = r.held_out_homes;
  m.figures = figures.dump();
  m.git_revision = r.provenance.value("git_revision", std::string("unknown"));
  m.provenance = r.provenance.dump();
  writeWayNetManifest((out / "model.json").string(), m);
  result.figures = figures;
  return result;
}

WorkerTrainResult trainWorker(const demos::DemoFrames& data, const WorkerTrainRequest& r) {
  const WorkerPreset& p = r.preset;
  const fs::path out(r.out);
  WorkerTrainResult result;
  result.model_json = (out / "model.json").string();
  if (r.resume && fs::exists(result.model_json)) {
    result.figures = nlohmann::json::parse(readWorkerManifest(result.model_json).figures);
    return result;
  }
  fs::create_directories(out);
  learn::configureTorchThreads(r.threads > 0 ? r.threads : hardwareThreads());
  auto labelled = [&](const std::vector<size_t>& from) {
    std::vector<size_t> keep;
    for (size_t i : from)
      if (data.decision(i).actions.count > 0 && workerClassOf(static_cast<int>(data.decision(i).actions[0])) >= 0)
        keep.push_back(i);
    return keep;
  };
  const std::vector<size_t> train = labelled(decisionsIn(data, r.held_out_homes, false));
  const std::vector<size_t> held = labelled(decisionsIn(data, r.held_out_homes, true));
  if (train.empty()) fail("train worker: no training decision has an action");
  auto label = [&](size_t i) { return workerClassOf(static_cast<int>(data.decision(i).actions[0])); };
  std::array<double, kWorkerClasses> counts{};
  for (size_t i : train) counts[static_cast<size_t>(label(i))] += 1.0;
  std::vector<float> weights(kWorkerClasses);
  for (int c = 0; c < kWorkerClasses; ++c)  // n / (classes * n_c); an absent class weighs 0
    weights[static_cast<size_t>(c)] = counts[static_cast<size_t>(c)] > 0
        ? static_cast<float>(static_cast<double>(train.size()) / (kWorkerClasses * counts[static_cast<size_t>(c)]))
        : 0.0f;
  const torch::Tensor class_weights = torch::tensor(weights);

  torch::manual_seed(r.seed);
  WorkerNet net(p);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(p.lr));
  learn::TrainerConfig tc;
  tc.out = r.out;
  tc.epochs = p.epochs;
  tc.batch_size = p.batch;
  tc.width = r.frame_width;
  tc.height = r.frame_height;
  tc.render_workers = std::max(1, r.render_workers);
  tc.seed = r.seed;
  tc.resume = r.resume;
  tc.label = "train worker-cl";
  tc.settings = {{"preset", workerPresetJson(p)}, {"frame", {r.frame_width, r.frame_height}}, {"seed", r.seed},
                 {"decisions", data.size()}};
  tc.plan = [&](std::mt19937_64& rng) {
    std::vector<size_t> order = sampleOrder(train.size(), &rng);
    for (size_t& o : order) o = train[o];
    return splitBatches(order, static_cast<size_t>(p.batch));
  };
  learn::Trainer trainer(tc, *net, optimizer);
  trainer.restore();
  const size_t depth_size = static_cast<size_t>(p.depth_width * p.depth_height);
  const size_t plane = static_cast<size_t>(r.frame_width * r.frame_height);
  std::vector<float> depth, target;
  std::vector<int64_t> labels;
  auto inputs = [&](const ImageBatch& b) {
    depth.resize(b.count() * depth_size);
    target.resize(2 * b.count());
    labels.resize(b.count());
    for (size_t k = 0; k < b.count(); ++k) {
      packWorkerDepth(b.rgbd.data() + (4 * k + 3) * plane, r.frame_width, r.frame_height, p,
                      depth.data() + k * depth_size);
      target[2 * k] = static_cast<float>(data.decision(b.samples[k]).click.u / kClickWidth);
      target[2 * k + 1] = static_cast<float>(data.decision(b.samples[k]).click.v / kClickHeight);
      labels[k] = label(b.samples[k]);
    }
    const auto n = static_cast<int64_t>(b.count());
    return std::make_tuple(torch::from_blob(depth.data(), {n, static_cast<int64_t>(depth_size)}),
                           torch::from_blob(target.data(), {n, 2}), torch::from_blob(labels.data(), {n}, torch::kLong));
  };
  // Held-out accuracy, per class.
  std::array<double, kWorkerClasses> correct{}, total{};
  auto score = [&]() {
    torch::NoGradGuard no_grad;
    correct.fill(0.0);
    total.fill(0.0);
    demos::FramePrefetcher loader(data, splitBatches(held, 256), r.frame_width, r.frame_height,
                                  tc.render_workers);
    ImageBatch b;
    while (loader.next(b)) {
      const auto [d, w, y] = inputs(b);
      const torch::Tensor pred = net->forward(d, w).argmax(1);
      for (size_t k = 0; k < b.count(); ++k) {
        const auto c = static_cast<size_t>(y[static_cast<int64_t>(k)].item<int64_t>());
        total[c] += 1.0;
        correct[c] += pred[static_cast<int64_t>(k)].item<int64_t>() == static_cast<int64_t>(c) ? 1.0 : 0.0;
      }
    }
    double all = 0.0, n = 0.0;
    for (int c = 0; c < kWorkerClasses; ++c) {
      all += correct[static_cast<size_t>(c)];
      n += total[static_cast<size_t>(c)];
    }
    return n > 0 ? all / n : std::nan("");
  };
  trainer.fit(
      data,
      [&](const ImageBatch& b) {
        const auto [d, w, y] = inputs(b);
        const torch::Tensor loss = torch::nn::functional::cross_entropy(
            net->forward(d, w), y, torch::nn::functional::CrossEntropyFuncOptions().weight(class_weights));
        optimizer.zero_grad();
        loss.backward();
        optimizer.step();
        const double l = loss.item<double>();
        if (!std::isfinite(l)) fail("train worker: the loss is not finite ({})", l);
        return l;
      },
      held.empty() ? learn::Trainer::Validate{} : learn::Trainer::Validate(score));
  learn::saveModule(*net, out / "worker.pt");

  nlohmann::ordered_json figures;
  const double accuracy = held.empty() ? std::nan("") : score();
  figures["held_out_decisions"] = held.size();
  figures["held_out_accuracy"] = accuracy;
  static const char* kNames[kWorkerClasses] = {"forward", "left", "right"};
  for (int c = 0; c < kWorkerClasses; ++c) {
    const auto k = static_cast<size_t>(c);
    figures["held_out_accuracy_per_class"][kNames[c]] = total[k] > 0 ? correct[k] / total[k] : std::nan("");
    figures["train_class_counts"][kNames[c]] = counts[k];
    figures["class_weights"][kNames[c]] = weights[k];
  }
  std::vector<double> losses, val;
  for (const auto& e : trainer.history()) {
    losses.push_back(e.loss);
    val.push_back(e.val_loss);
  }
  figures["loss_per_epoch"] = losses;
  figures["held_out_accuracy_per_epoch"] = val;
  figures["training_seconds"] = trainer.wallSeconds();

  WorkerManifest m;
  m.weights_fnv1a64 = fileFnv1aHex((out / m.weights).string());
  m.preset = p;
  m.frame_width = r.frame_width;
  m.frame_height = r.frame_height;
  m.seed = r.seed;
  m.deviations_from_paper =
      learn::deviationsFromPaper(workerPresetJson(workerPreset("paper")), workerPresetJson(p), "name").dump();
  m.demos = pathName(r.demos_dir);
  m.demos_manifest_fnv1a64 = dataManifestHash(r.demos_dir);
  m.train_decisions = train.size();
  m.held_out_homes = r.held_out_homes;
  m.figures = figures.dump();
  m.git_revision = r.provenance.value("git_revision", std::string("unknown"));
  m.provenance = r.provenance.dump();
  writeWorkerManifest((out / "model.json").string(), m);
  result.figures = figures;
  return result;
}

}  // namespace navbench::feudalnav
