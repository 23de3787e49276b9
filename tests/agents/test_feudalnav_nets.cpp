// FeudalNav's networks learn what they must: WayNet fits a handful of
// frames' clicks far below the centre-click baseline, and the Cl worker
// learns the Det rule's mapping from (depth, waypoint) to actions.
#include "agents/DetWorker.h"
#include "agents/feudalnav/FeudalNavNets.h"
#include "agents/feudalnav/train/FeudalNavTraining.h"
#include "agents/feudalnav/WayNetView.h"
#include "core/SeededRng.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace navbench::feudalnav {
namespace {

TEST(WayNet, OverfitsAHandfulOfFramesBelowTheCentreClick) {
  torch::manual_seed(3);
  const WayNetPreset p = wayNetPreset("quick");
  const int n = 8, c = wayNetChannels(WayNetInput::RgbdM);
  // Frames whose bright square marks where the click is.
  torch::Tensor x = torch::rand({n, c, p.height, p.width}) * 0.2;
  torch::Tensor y = torch::rand({n, 2}) * 0.8 + 0.1;
  for (int i = 0; i < n; ++i) {
    const int u = static_cast<int>(y[i][0].item<float>() * p.width), v = static_cast<int>(y[i][1].item<float>() * p.height);
    x.index_put_({i, torch::indexing::Slice(), torch::indexing::Slice(std::max(0, v - 3), v + 3),
                  torch::indexing::Slice(std::max(0, u - 3), u + 3)},
                 1.0);
  }
  const double centre = torch::mse_loss(torch::full({n, 2}, 0.5), y).item<double>();
  WayNet net(WayNetInput::RgbdM, p);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(3e-3));
  double loss = 0.0;
  for (int step = 0; step < 300; ++step) {
    const torch::Tensor l = torch::mse_loss(net->forward(x), y);
    opt.zero_grad();
    l.backward();
    opt.step();
    loss = l.item<double>();
  }
  net->eval();
  torch::NoGradGuard no_grad;
  const double eval_loss = torch::mse_loss(net->forward(x), y).item<double>();
  EXPECT_LT(loss, 0.1 * centre) << "centre-click loss " << centre;
  EXPECT_LT(eval_loss, 0.5 * centre) << "in eval mode (batch-norm statistics)";
}

TEST(WorkerNet, LearnsTheDetRuleOnSyntheticData) {
  torch::manual_seed(5);
  WorkerPreset p = workerPreset("quick");
  constexpr int W = 64, H = 48, n = 2048;
  SeededRng rng(9);
  std::vector<float> depth(static_cast<size_t>(n) * p.depth_width * p.depth_height), wp(2 * n);
  std::vector<int64_t> label;
  std::vector<size_t> keep;
  std::vector<float> frame(W * H);
  for (int i = 0; i < n; ++i) {
    const float d = rng.uniform(0.0f, 1.0f) < 0.3f ? 0.2f : 3.0f;  // blocked ahead, or room to walk
    std::fill(frame.begin(), frame.end(), d);
    const agents::Click click{rng.uniform(0.0f, 640.0f), rng.uniform(0.0f, 480.0f)};
    cv::Mat full(480, 640, CV_32FC1, cv::Scalar(d));
    const agents::DetActions a = agents::detWorkerActions(click, full);
    if (a.count == 0) continue;
    packWorkerDepth(frame.data(), W, H, p, depth.data() + keep.size() * p.depth_width * p.depth_height);
    wp[2 * keep.size()] = static_cast<float>(click.u / 640.0);
    wp[2 * keep.size() + 1] = static_cast<float>(click.v / 480.0);
    label.push_back(workerClassOf(static_cast<int>(a[0])));
    keep.push_back(static_cast<size_t>(i));
  }
  const auto m = static_cast<int64_t>(keep.size());
  const torch::Tensor d = torch::from_blob(depth.data(), {m, p.depth_width * p.depth_height});
  const torch::Tensor w = torch::from_blob(wp.data(), {m, 2});
  const torch::Tensor y = torch::from_blob(label.data(), {m}, torch::kLong);
  WorkerNet net(p);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(3e-3));
  for (int epoch = 0; epoch < 60; ++epoch)
    for (int64_t b = 0; b < m; b += 128) {
      const int64_t e = std::min(m, b + 128);
      const torch::Tensor l = torch::nn::functional::cross_entropy(net->forward(d.slice(0, b, e), w.slice(0, b, e)),
                                                                   y.slice(0, b, e));
      opt.zero_grad();
      l.backward();
      opt.step();
    }
  torch::NoGradGuard no_grad;
  const double accuracy = (net->forward(d, w).argmax(1) == y).to(torch::kFloat).mean().item<double>();
  EXPECT_GT(accuracy, 0.93);
}

}  // namespace
}  // namespace navbench::feudalnav
