#pragma once
// The BC baselines' networks (BcConfig.h describes them). Torch code: built
// into the torch plugin only.
#include "agents/bc/BcConfig.h"
#include "learn/ResNet.h"

#include <torch/nn.h>

namespace navbench::bc {

/// bc_gru: features (B x T x F) of the frames and (B x F) of the goal,
/// previous-action tokens (B x T, int64) -> logits (B x T x 4); `h` is the
/// GRU state (2 x B x hidden), updated.
struct BcGruNetImpl : torch::nn::Module {
  BcGruNetImpl(int feature_dim, int hidden);
  torch::Tensor forward(const torch::Tensor& frames, const torch::Tensor& goal, const torch::Tensor& previous,
                        torch::Tensor& h);
  torch::nn::Linear project{nullptr}, head{nullptr};
  torch::nn::Embedding action{nullptr};
  torch::nn::GRU gru{nullptr};
  int hidden;
};
TORCH_MODULE(BcGruNet);

/// bc_metric_map: maps (B x 2 x S x S: occupied, seen) , frame and goal
/// features (B x F), previous-action tokens (B) -> logits (B x 4).
struct BcMapNetImpl : torch::nn::Module {
  BcMapNetImpl(int feature_dim, int map_width, int hidden);
  torch::Tensor forward(const torch::Tensor& maps, const torch::Tensor& frame, const torch::Tensor& goal,
                        const torch::Tensor& previous);
  torch::nn::Sequential map_encoder{nullptr};
  torch::nn::Linear project{nullptr}, fc1{nullptr}, fc2{nullptr};
  torch::nn::Embedding action{nullptr};
};
TORCH_MODULE(BcMapNet);

/// Egocentric map cells (kUnknown/kFree/kOccupied) -> the network's two
/// channels (occupied; seen) as floats: `count` maps of size x size cells.
torch::Tensor mapChannels(const uint8_t* cells, int64_t count, int size);

}  // namespace navbench::bc
