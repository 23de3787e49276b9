#include "agents/feudalnav/train/ClickTraining.h"

#include "core/PortablePath.h"
#include "core/AtomicFile.h"

#include "core/Error.h"
#include "core/FileHash.h"
#include "core/ParallelFor.h"
#include "demos/Trajectory.h"
#include "learn/ResNet.h"
#include "learn/Trainer.h"
#include "learn/TorchThreads.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

namespace navbench::feudalnav {

namespace fs = std::filesystem;

namespace {

/// Three strided convolutions and a small head: enough to learn where the
/// free space is in a 64x48 frame, fast enough for tests.
struct TinyClickNetImpl : torch::nn::Module {
  TinyClickNetImpl() {
    c1 = register_module("c1", torch::nn::Conv2d(torch::nn::Conv2dOptions(4, 16, 5).stride(2).padding(2)));
    c2 = register_module("c2", torch::nn::Conv2d(torch::nn::Conv2dOptions(16, 32, 3).stride(2).padding(1)));
    c3 = register_module("c3", torch::nn::Conv2d(torch::nn::Conv2dOptions(32, 64, 3).stride(2).padding(1)));
    f1 = register_module("f1", torch::nn::Linear(64 * 3 * 4, 64));
    f2 = register_module("f2", torch::nn::Linear(64, 2));
  }
  torch::Tensor forward(torch::Tensor x) {
    x = torch::relu(c3(torch::relu(c2(torch::relu(c1(x))))));
    x = torch::adaptive_avg_pool2d(x, {3, 4}).flatten(1);
    return f2(torch::relu(f1(x)));
  }
  torch::nn::Conv2d c1{nullptr}, c2{nullptr}, c3{nullptr};
  torch::nn::Linear f1{nullptr}, f2{nullptr};
};
TORCH_MODULE(TinyClickNet);

/// The preset's network as one module with forward(N x 4 x H x W) -> N x 2.
struct ClickNetImpl : torch::nn::Module {
  explicit ClickNetImpl(const ClickNetPreset& p) {
    if (p.arch == "tiny")
      tiny = register_module("tiny", TinyClickNet());
    else
      resnet = register_module("resnet", learn::ResNet18(learn::ResNetConfig{4, p.resnet_width, 2}));
  }
  torch::Tensor forward(const torch::Tensor& x) {
    return torch::sigmoid(tiny ? tiny->forward(x) : resnet->forward(x));
  }
  TinyClickNet tiny{nullptr};
  learn::ResNet18 resnet{nullptr};
};
TORCH_MODULE(ClickNet);

/// RGB as rendered, depth / 10 m clipped to [0, 1].
torch::Tensor inputOf(const ImageBatch& b) {
  const torch::Tensor x = torch::from_blob(const_cast<float*>(b.rgbd.data()),
                                           {static_cast<int64_t>(b.count()), 4, b.height, b.width});
  return torch::cat({x.slice(1, 0, 3), (x.slice(1, 3, 4) / 10.0f).clamp(0.0f, 1.0f)}, 1);
}


}  // namespace

/// Clicks at the click camera's size, as fractions of it: u0, v0, u1, v1, ...
std::vector<float> clickTargets(const demos::DemoFrames& d) {
  const sim::CameraSpec click_camera;
  std::vector<float> out(2 * d.size());
  for (size_t i = 0; i < d.size(); ++i) {
    out[2 * i] = static_cast<float>(d.decision(i).click.u / click_camera.width);
    out[2 * i + 1] = static_cast<float>(d.decision(i).click.v / click_camera.height);
  }
  return out;
}

/// mse_loss of always answering (u, v): the mean of both squared errors.
double constantLoss(const std::vector<float>& clicks, double u, double v) {
  double sum = 0.0;
  for (size_t i = 0; i + 1 < clicks.size(); i += 2)
    sum += 0.5 * ((clicks[i] - u) * (clicks[i] - u) + (clicks[i + 1] - v) * (clicks[i + 1] - v));
  return clicks.empty() ? 0.0 : sum / static_cast<double>(clicks.size() / 2);
}

ClickTrainResult trainClickNet(const demos::DemoFrames& all, const ClickTrainRequest& r,
                               const std::function<void(int)>& after_epoch) {
  const ClickNetPreset& p = r.preset;
  if (p.arch != "tiny" && p.arch != "resnet18") fail("click net: unknown arch '{}'", p.arch);
  if (all.size() == 0) fail("click net: '{}' holds no decisions", r.demos_dir);
  // Every sixth trajectory is held out: the loss on frames never trained on.
  std::vector<demos::Trajectory> train_set, held_set;
  for (size_t k = 0; k < all.trajectories().size(); ++k)
    (k % 6 == 5 ? held_set : train_set).push_back(all.trajectories()[k]);
  const demos::DemoFrames data(std::move(train_set), all.scenes(), all.cameraHeight());
  const demos::DemoFrames held(std::move(held_set), all.scenes(), all.cameraHeight());
  learn::configureTorchThreads(r.threads > 0 ? r.threads : hardwareThreads());
  torch::manual_seed(r.seed);
  ClickNet net(p);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(p.lr));

  const std::vector<float> clicks = clickTargets(data), held_clicks = clickTargets(held);
  double mean_u = 0.0, mean_v = 0.0;
  for (size_t i = 0; i + 1 < clicks.size(); i += 2) {
    mean_u += clicks[i];
    mean_v += clicks[i + 1];
  }
  mean_u /= static_cast<double>(data.size());
  mean_v /= static_cast<double>(data.size());
  const double baseline = constantLoss(clicks, mean_u, mean_v);
  const double held_baseline = constantLoss(held_clicks, mean_u, mean_v);

  learn::TrainerConfig tc;
  tc.out = r.out;
  tc.epochs = p.epochs;
  tc.batch_size = p.batch;
  tc.width = p.width;
  tc.height = p.height;
  tc.render_workers = std::max(1, r.render_workers);
  tc.seed = r.seed;
  tc.resume = r.resume;
  tc.label = "train clicknet";
  tc.settings = {{"arch", p.arch}, {"resnet_width", p.resnet_width}, {"input", {p.width, p.height}},
                 {"batch", p.batch},  {"lr", p.lr},                   {"seed", r.seed},
                 {"decisions", all.size()}};
  learn::Trainer trainer(tc, *net, optimizer);
  ClickTrainResult result;
  result.resumed_epochs = trainer.restore();
  result.baseline = baseline;
  std::vector<float> target;
  auto lossOf = [&](const ImageBatch& b, const std::vector<float>& from) {
    target.resize(2 * b.count());
    for (size_t k = 0; k < b.count(); ++k) {
      target[2 * k] = from[2 * b.samples[k]];
      target[2 * k + 1] = from[2 * b.samples[k] + 1];
    }
    const torch::Tensor y = torch::from_blob(target.data(), {static_cast<int64_t>(b.count()), 2});
    return torch::mse_loss(net->forward(inputOf(b)), y);
  };
  learn::Trainer::Validate validate;
  if (held.size() > 0)
    validate = [&] {
      torch::NoGradGuard no_grad;
      net->eval();
      demos::FramePrefetcher loader(held, splitBatches(sampleOrder(held.size()), static_cast<size_t>(p.batch)),
                                    p.width, p.height, tc.render_workers);
      ImageBatch b;
      double sum = 0.0;
      while (loader.next(b)) sum += lossOf(b, held_clicks).item<double>() * static_cast<double>(b.count());
      return sum / static_cast<double>(held.size());
    };
  trainer.fit(
      data,
      [&](const ImageBatch& b) {
        const torch::Tensor loss = lossOf(b, clicks);
        optimizer.zero_grad();
        loss.backward();
        optimizer.step();
        return loss.item<double>();
      },
      validate,
      [&](const learn::EpochRecord& e) {
        if (after_epoch) after_epoch(e.epoch);
      });
  for (const learn::EpochRecord& e : trainer.history()) {
    result.losses.push_back(e.loss);
    if (std::isfinite(e.val_loss)) result.held_out_losses.push_back(e.val_loss);
  }
  result.held_out_baseline = held_baseline;
  result.wall_seconds = trainer.wallSeconds();

  // The model: weights, then the manifest (last, so a model.json means done).
  const fs::path out(r.out);
  try {
    torch::serialize::OutputArchive archive;
    net->save(archive);
    archive.save_to((out / "model.pt.tmp").string());
  } catch (const c10::Error& e) {
    fail("cannot write '{}': {}", (out / "model.pt").string(), e.what_without_backtrace());
  }
  std::error_code ec;
  fs::rename(out / "model.pt.tmp", out / "model.pt", ec);
  if (ec) fail("cannot write '{}': {}", (out / "model.pt").string(), ec.message());
  nlohmann::ordered_json m;
  m["kind"] = "click_net";
  m["format"] = 1;
  m["weights"] = "model.pt";
  m["weights_fnv1a64"] = fileFnv1aHex((out / "model.pt").string());
  m["config"] = {{"preset", p.name}, {"arch", p.arch},   {"resnet_width", p.resnet_width},
                 {"input", {p.width, p.height}},   {"channels", "rgb [0,1], depth / 10 m clipped to [0,1]"},
                 {"output", "click (u / 640, v / 480)"}, {"epochs", p.epochs}, {"batch", p.batch},
                 {"lr", p.lr},         {"seed", r.seed}};
  const fs::path manifest = fs::path(r.demos_dir) / "manifest.json";
  m["data"] = {{"demos", pathName(r.demos_dir)},
               {"manifest_fnv1a64", fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none")},
               {"trajectories", all.trajectories().size()},
               {"decisions", all.size()},
               {"held_out", "every sixth trajectory (index % 6 == 5)"},
               {"train_decisions", data.size()},
               {"held_out_decisions", held.size()}};
  m["git_revision"] = r.provenance.value("git_revision", std::string("unknown"));
  m["provenance"] = r.provenance;
  m["wall_seconds"] = result.wall_seconds;
  nlohmann::ordered_json losses;
  losses["final"] = result.losses.empty() ? 0.0 : result.losses.back();
  losses["mean_click_baseline"] = baseline;
  losses["per_epoch"] = result.losses;
  if (!result.held_out_losses.empty()) {
    losses["held_out_final"] = result.held_out_losses.back();
    losses["held_out_mean_click_baseline"] = held_baseline;  // the training set's mean click
    losses["held_out_per_epoch"] = result.held_out_losses;
  }
  m["losses"] = losses;
  result.model_json = (out / "model.json").string();
  writeFileAtomic(result.model_json, m.dump(2) + "\n");
  return result;
}

}  // namespace navbench::feudalnav
