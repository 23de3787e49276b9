#include "agents/feudalnav/FeudalNavNets.h"

#include <torch/torch.h>

namespace navbench::feudalnav {

WayNetImpl::WayNetImpl(WayNetInput input, const WayNetPreset& preset) {
  resnet = register_module("resnet", learn::ResNet18(learn::ResNetConfig{wayNetChannels(input), preset.resnet_width, 2}));
}

torch::Tensor WayNetImpl::forward(const torch::Tensor& x) { return torch::sigmoid(resnet->forward(x)); }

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
