#pragma once
// The high-level manager's isomap imitator, features -> 2-D map coordinates
// (HlmModel.h's IsomapImitator): its network, shared by training
// (train/HlmTraining.cpp) and the loader. Torch header.
#include <torch/torch.h>

namespace navbench::feudalnav {

/// The latent features' size (the encoder's dimension).
inline constexpr int kLatentDimension = 128;

/// The two-layer imitator MLP.
struct ImitatorNetImpl : torch::nn::Module {
  explicit ImitatorNetImpl(int in = kLatentDimension, int hidden = 256) {
    fc1 = register_module("fc1", torch::nn::Linear(in, hidden));
    fc2 = register_module("fc2", torch::nn::Linear(hidden, 2));
  }
  torch::Tensor forward(const torch::Tensor& x) { return fc2(torch::relu(fc1(x))); }
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(ImitatorNet);

}  // namespace navbench::feudalnav
