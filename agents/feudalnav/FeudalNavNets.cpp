#include "agents/feudalnav/FeudalNavNets.h"

#include <torch/torch.h>

#include <algorithm>
#include <utility>

namespace navbench::feudalnav {

WayNetImpl::WayNetImpl(WayNetInput input, const WayNetPreset& preset) : preset_(preset) {
  checkWayNetPreset(preset);
  const int outputs = heatmap() ? preset.grid_rows * preset.grid_cols : 2;
  resnet = register_module("resnet", learn::ResNet18(learn::ResNetConfig{wayNetChannels(input), preset.resnet_width, outputs}));
}

torch::Tensor WayNetImpl::logits(const torch::Tensor& x) { return resnet->forward(x); }

torch::Tensor WayNetImpl::waypoints(const torch::Tensor& logits) const {
  return heatmap() ? decodeHeatmap(logits, preset_.grid_rows, preset_.grid_cols) : torch::sigmoid(logits);
}

torch::Tensor WayNetImpl::forward(const torch::Tensor& x) { return waypoints(logits(x)); }

torch::Tensor WayNetImpl::loss(const torch::Tensor& logits, const torch::Tensor& clicks) const {
  if (!heatmap()) return torch::mse_loss(torch::sigmoid(logits), clicks);
  const torch::Tensor target = heatmapTarget(clicks, preset_.grid_rows, preset_.grid_cols, preset_.sigma_cells);
  return -(target * torch::log_softmax(logits, 1)).sum(1).mean();
}

namespace {

/// The cell centres as fractions of the image: u of each column, v of each row.
std::pair<torch::Tensor, torch::Tensor> cellCentres(int rows, int cols) {
  return {(torch::arange(cols, torch::kFloat32) + 0.5) / cols, (torch::arange(rows, torch::kFloat32) + 0.5) / rows};
}

}  // namespace

torch::Tensor decodeHeatmap(const torch::Tensor& logits, int rows, int cols) {
  const int64_t n = logits.size(0);
  const torch::Tensor p = torch::softmax(logits.to(torch::kFloat32), 1).reshape({n, rows, cols});
  const torch::Tensor best = p.reshape({n, rows * cols}).argmax(1);
  const auto [cu, cv] = cellCentres(rows, cols);
  torch::Tensor out = torch::empty({n, 2});
  auto o = out.accessor<float, 2>();
  const auto a = p.accessor<float, 3>();
  const auto b = best.accessor<int64_t, 1>();
  const auto u = cu.accessor<float, 1>(), v = cv.accessor<float, 1>();
  for (int64_t k = 0; k < n; ++k) {
    const int r0 = static_cast<int>(b[k] / cols), c0 = static_cast<int>(b[k] % cols);
    double w = 0.0, su = 0.0, sv = 0.0;
    for (int r = std::max(0, r0 - 1); r <= std::min(rows - 1, r0 + 1); ++r)
      for (int c = std::max(0, c0 - 1); c <= std::min(cols - 1, c0 + 1); ++c) {
        w += a[k][r][c];
        su += a[k][r][c] * u[c];
        sv += a[k][r][c] * v[r];
      }
    o[k][0] = static_cast<float>(su / w);
    o[k][1] = static_cast<float>(sv / w);
  }
  return out;
}

torch::Tensor heatmapTarget(const torch::Tensor& clicks, int rows, int cols, double sigma_cells) {
  const auto [cu, cv] = cellCentres(rows, cols);
  // Distances in cells: (u - cu) * cols along a row, (v - cv) * rows down a column.
  const torch::Tensor du = (clicks.select(1, 0).unsqueeze(1) - cu.unsqueeze(0)) * cols;  // N x cols
  const torch::Tensor dv = (clicks.select(1, 1).unsqueeze(1) - cv.unsqueeze(0)) * rows;  // N x rows
  const double s2 = 2.0 * sigma_cells * sigma_cells;
  const torch::Tensor g = torch::exp(-(dv.pow(2).unsqueeze(2) + du.pow(2).unsqueeze(1)) / s2);  // N x rows x cols
  const torch::Tensor flat = g.reshape({clicks.size(0), rows * cols});
  return flat / flat.sum(1, true);
}

WorkerNetImpl::WorkerNetImpl(const WorkerPreset& p) {
  depth_head = register_module("depth_head", torch::nn::Linear(p.depth_width * p.depth_height, 256));
  waypoint_head = register_module("waypoint_head", torch::nn::Linear(2, 32));
  trunk1 = register_module("trunk1", torch::nn::Linear(256 + 32, 128));
  trunk2 = register_module("trunk2", torch::nn::Linear(128, kWorkerClasses));
  act_depth = register_module("act_depth", torch::nn::PReLU());
  act_waypoint = register_module("act_waypoint", torch::nn::PReLU());
  act_trunk = register_module("act_trunk", torch::nn::PReLU());
}

torch::Tensor WorkerNetImpl::forward(const torch::Tensor& depth, const torch::Tensor& waypoint) {
  const torch::Tensor h = torch::cat({act_depth(depth_head(depth)), act_waypoint(waypoint_head(waypoint))}, 1);
  return trunk2(act_trunk(trunk1(h)));
}

}  // namespace navbench::feudalnav
