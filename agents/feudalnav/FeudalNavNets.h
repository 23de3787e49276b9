#pragma once
// FeudalNav's mid- and low-level networks (torch; internal to the plugin):
//  - WayNet: ResNet-18 whose first convolution reads wayNetChannels(input)
//    channels (WayNetView.h), regressing the waypoint as sigmoid (u/W, v/H);
//  - the Cl worker: an MLP with PReLU, a projection head for the depth and
//    one for the waypoint, then two trunk layers to forward/left/right
//    logits (four layers in all).
#include "agents/feudalnav/FeudalNavConfig.h"
#include "learn/ResNet.h"

#include <torch/nn.h>

namespace navbench::feudalnav {

struct WayNetImpl : torch::nn::Module {
  WayNetImpl(WayNetInput input, const WayNetPreset& preset);
  /// N x channels x H x W -> N x 2 in (0, 1).
  torch::Tensor forward(const torch::Tensor& x);
  learn::ResNet18 resnet{nullptr};
};
TORCH_MODULE(WayNet);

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
