// FeudalNav's networks learn what they must: WayNet fits a handful of
// frames' clicks far below the centre-click baseline, and the Cl worker
// learns the Det rule's mapping from (depth, waypoint) to actions.
#include "agents/DetWorker.h"
#include "agents/feudalnav/FeudalNavNets.h"
#include "agents/feudalnav/train/ClickScores.h"
#include "agents/feudalnav/train/FeudalNavTraining.h"
#include "agents/feudalnav/WayNetView.h"
#include "core/SeededRng.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <utility>

namespace navbench::feudalnav {
namespace {

/// n frames of c channels at the preset's size whose bright square marks
/// where the click is, and the clicks (n x 2, (u/W, v/H) in [0.1, 0.9]).
std::pair<torch::Tensor, torch::Tensor> markedClicks(int n, int c, const WayNetPreset& p) {
  torch::Tensor x = torch::rand({n, c, p.height, p.width}) * 0.2;
  torch::Tensor y = torch::rand({n, 2}) * 0.8 + 0.1;
  for (int i = 0; i < n; ++i) {
    const int u = static_cast<int>(y[i][0].item<float>() * p.width), v = static_cast<int>(y[i][1].item<float>() * p.height);
    x.index_put_({i, torch::indexing::Slice(), torch::indexing::Slice(std::max(0, v - 3), v + 3),
                  torch::indexing::Slice(std::max(0, u - 3), u + 3)},
                 1.0);
  }
  return {x, y};
}

TEST(WayNet, OverfitsAHandfulOfFramesBelowTheCentreClick) {
  torch::manual_seed(3);
  const WayNetPreset p = wayNetPreset("quick");
  const int n = 8, c = wayNetChannels(WayNetInput::RgbdM);
  const auto [x, y] = markedClicks(n, c, p);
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

TEST(WayNetHeatmap, DecodesTheBestCellRefinedByItsNeighboursOnly) {
  constexpr int rows = 3, cols = 4;
  // Two equal adjacent cells, (1, 1) and (1, 2): the refinement lands between their centres.
  torch::Tensor logits = torch::full({2, rows * cols}, -60.0f);
  logits[0][1 * cols + 1] = 0.0f;
  logits[0][1 * cols + 2] = 0.0f;
  // The best cell (0, 0) at 0.6 and a far one (2, 3) at 0.4: the far one is outside the 3 x 3 window.
  logits[1][0] = std::log(0.6f);
  logits[1][2 * cols + 3] = std::log(0.4f);
  const torch::Tensor w = decodeHeatmap(logits, rows, cols);
  EXPECT_NEAR(w[0][0].item<float>(), 0.5f * (1.5f + 2.5f) / cols, 1e-5);  // 0.5
  EXPECT_NEAR(w[0][1].item<float>(), 1.5f / rows, 1e-5);                  // 0.5
  EXPECT_NEAR(w[1][0].item<float>(), 0.5f / cols, 1e-5);
  EXPECT_NEAR(w[1][1].item<float>(), 0.5f / rows, 1e-5);
}

TEST(WayNetHeatmap, TargetIsAGaussianAtTheClickSummingToOne) {
  constexpr int rows = 15, cols = 20;
  // The click at the centre of cell (4, 7): u = 7.5 / 20, v = 4.5 / 15.
  const torch::Tensor clicks = torch::tensor({7.5f / cols, 4.5f / rows}).reshape({1, 2});
  const double sigma = 1.0;
  const torch::Tensor t = heatmapTarget(clicks, rows, cols, sigma).reshape({rows, cols});
  EXPECT_NEAR(t.sum().item<double>(), 1.0, 1e-5);
  EXPECT_EQ(t.argmax().item<int64_t>(), 4 * cols + 7);
  const double centre = t[4][7].item<double>();
  // One cell away: exp(-1 / (2 sigma^2)) of the centre, alike in all four directions.
  for (const auto& [r, c] : std::vector<std::pair<int, int>>{{3, 7}, {5, 7}, {4, 6}, {4, 8}})
    EXPECT_NEAR(t[r][c].item<double>() / centre, std::exp(-0.5), 1e-5) << r << "," << c;
  EXPECT_NEAR(t[5][8].item<double>() / centre, std::exp(-1.0), 1e-5);  // diagonal: distance^2 = 2
}

TEST(WayNetHeatmap, OverfitsAHandfulOfFramesBelowTheCentreClick) {
  torch::manual_seed(3);
  WayNetPreset p = wayNetPreset("quick");
  p.head = "heatmap";
  const int n = 8, c = wayNetChannels(WayNetInput::RgbdM);
  const auto [x, y] = markedClicks(n, c, p);
  const auto pixels = [](const torch::Tensor& a, const torch::Tensor& b) {
    return ((a - b) * torch::tensor({640.0f, 480.0f})).pow(2).sum(1).sqrt().mean().item<double>();
  };
  const double centre = pixels(torch::full({n, 2}, 0.5), y);
  WayNet net(WayNetInput::RgbdM, p);
  ASSERT_TRUE(net->heatmap());
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(3e-3));
  for (int step = 0; step < 300; ++step) {
    const torch::Tensor l = net->loss(net->logits(x), y);
    opt.zero_grad();
    l.backward();
    opt.step();
  }
  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor w = net->forward(x);
  ASSERT_EQ(w.size(1), 2);
  // A cell is 32 x 32 px at 640 x 480: the decoded click lies within about a cell of the truth.
  EXPECT_LT(pixels(w, y), 0.25 * centre) << "centre-click error " << centre << " px";
}

TEST(ClickTally, PixelErrorWithinAndTheDetRulesAgreement) {
  const cv::Mat clear(72, 96, CV_32FC1, cv::Scalar(3.0f));  // room ahead: a click above 0.6 H walks
  ClickTally t;
  EXPECT_TRUE(std::isnan(t.meanPixelError()));
  // 1. 30, 40 px off (50 px: not within 48), both in the no-turn band and above the floor line: agree (forward).
  t.add({320, 240}, {350, 280}, clear);
  // 2. 40 px off (within), but across the turn band's edge (|u - 320| <= 64): turn right + forward against forward.
  t.add({390, 200}, {350, 200}, clear);
  // 3. Exactly on the expert's click: within and agreeing.
  t.add({100, 100}, {100, 100}, clear);
  EXPECT_EQ(t.count(), 3u);
  EXPECT_NEAR(t.meanPixelError(), (50.0 + 40.0 + 0.0) / 3, 1e-9);
  EXPECT_NEAR(t.withinFraction(), 2.0 / 3, 1e-12);
  EXPECT_NEAR(t.actionAgreement(), 2.0 / 3, 1e-12);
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
