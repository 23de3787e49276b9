#pragma once
// NRNS's two goal heads on [current view || goal] features:
//  - SwitchMlp: is the goal near enough to go for it? [F || F] -> 512, ReLU,
//    dropout 0.5 -> the switch (a logit; NRNS goes at sigmoid >= 0.55), the
//    distance (sigmoid of 1 - min(rho, 3) / 3) and the bearing (cos, sin).
//  - GoalMlp: where is it? a shared F -> 512 layer on each feature, their
//    difference -> 512 -> 256 (ReLU, dropout 0.5) -> (rho meters, phi radians).
// Torch code: built into the torch plugin only.
#include <torch/nn.h>

namespace navbench::nrns {

struct SwitchOutput {
  torch::Tensor switch_logit;  ///< B
  torch::Tensor closeness;     ///< B, in (0, 1): 1 - min(rho, 3) / 3
  torch::Tensor bearing;       ///< B x 2: (cos, sin) of the goal's bearing
};

struct SwitchMlpImpl : torch::nn::Module {
  explicit SwitchMlpImpl(int64_t feature_dim);
  SwitchOutput forward(const torch::Tensor& current, const torch::Tensor& goal);
  torch::nn::Linear hidden{nullptr}, switch_head{nullptr}, distance_head{nullptr}, bearing_head{nullptr};
  torch::nn::Dropout dropout{nullptr};
};
TORCH_MODULE(SwitchMlp);

struct GoalMlpImpl : torch::nn::Module {
  explicit GoalMlpImpl(int64_t feature_dim);
  /// B x 2: (rho, phi) of the goal from the current view.
  torch::Tensor forward(const torch::Tensor& current, const torch::Tensor& goal);
  torch::nn::Linear shared{nullptr}, fc1{nullptr}, fc2{nullptr}, out{nullptr};
  torch::nn::Dropout dropout{nullptr};
};
TORCH_MODULE(GoalMlp);

}  // namespace navbench::nrns
