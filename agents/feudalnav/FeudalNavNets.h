#pragma once
// FeudalNav's mid- and low-level networks (torch; internal to the plugin):
//  - WayNet: ResNet-18 whose first convolution reads wayNetChannels(input)
//    channels (WayNetView.h), with one of two heads (WayNetPreset::head):
//    regression of the waypoint as sigmoid (u/W, v/H), or logits over a grid
//    of image cells, decoded to (u/W, v/H) by decodeHeatmap;
//  - the Cl worker: an MLP with PReLU, a projection head for the depth and
//    one for the waypoint, then two trunk layers to forward/left/right
//    logits (four layers in all).
#include "agents/feudalnav/FeudalNavConfig.h"
#include "learn/ResNet.h"

#include <torch/nn.h>

namespace navbench::feudalnav {

struct WayNetImpl : torch::nn::Module {
  WayNetImpl(WayNetInput input, const WayNetPreset& preset);
  /// N x channels x H x W -> the head's raw output: N x 2 (regression,
  /// before the sigmoid) or N x (grid_rows * grid_cols) logits, row-major.
  torch::Tensor logits(const torch::Tensor& x);
  /// The waypoint of logits(x), N x 2 in [0, 1]: (u/W, v/H).
  torch::Tensor waypoints(const torch::Tensor& logits) const;
  /// waypoints(logits(x)).
  torch::Tensor forward(const torch::Tensor& x);
  /// The training loss of logits(x) against the clicks (N x 2, (u/W, v/H)):
  /// MSE of the waypoints, or cross-entropy against heatmapTarget.
  torch::Tensor loss(const torch::Tensor& logits, const torch::Tensor& clicks) const;
  bool heatmap() const { return preset_.head == "heatmap"; }
  learn::ResNet18 resnet{nullptr};

 private:
  WayNetPreset preset_;
};
TORCH_MODULE(WayNet);

/// N x (rows * cols) logits (row-major cells over the image) -> N x 2 in
/// [0, 1]: the centre of the most probable cell, refined by the
/// probability-weighted mean of the centres of the (up to) 3 x 3 cells
/// around it (their probabilities renormalised).
torch::Tensor decodeHeatmap(const torch::Tensor& logits, int rows, int cols);

/// N x 2 clicks (u/W, v/H) -> N x (rows * cols) targets: a Gaussian of
/// sigma_cells (in cells) around each click, evaluated at the cell centres
/// and normalised to sum to 1.
torch::Tensor heatmapTarget(const torch::Tensor& clicks, int rows, int cols, double sigma_cells);

/// The worker's classes, in logit order.
inline constexpr int kWorkerClasses = 3;  ///< 0 forward, 1 left, 2 right

struct WorkerNetImpl : torch::nn::Module {
  explicit WorkerNetImpl(const WorkerPreset& preset);
  /// depth: N x (depth_height * depth_width); waypoint: N x 2 (u/W, v/H) -> N x 3 logits.
  torch::Tensor forward(const torch::Tensor& depth, const torch::Tensor& waypoint);
  torch::nn::Linear depth_head{nullptr}, waypoint_head{nullptr}, trunk1{nullptr}, trunk2{nullptr};
  torch::nn::PReLU act_depth{nullptr}, act_waypoint{nullptr}, act_trunk{nullptr};
};
TORCH_MODULE(WorkerNet);

}  // namespace navbench::feudalnav
