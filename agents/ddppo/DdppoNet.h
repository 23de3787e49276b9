#pragma once
// The DD-PPO policy (DdppoConfig.h describes it) and the frames it reads.
// Torch code: built into the torch plugin only.
#include "agents/ddppo/DdppoConfig.h"

#include "sim/Observation.h"

#include <opencv2/core.hpp>
#include <torch/nn.h>

#include <utility>

namespace navbench::ddppo {

/// One RGB-D frame as the policy reads it, written to `out` (4 x size x size
/// bytes: R, G, B, depth): the square centre crop of the frame (side = its
/// height), nearest-pixel resized to size x size (a frame already that size
/// is taken as is); depth is min(d / 10 m, 1) in 256 levels. Training renders
/// frames at size x size with the crop's field of view, so both ways sample
/// the same rays.
void packFrame(const cv::Mat& rgb, const cv::Mat& depth, int size, uint8_t* out);
inline constexpr float kDepthRangeM = 10.0f;

struct DdppoNetImpl : torch::nn::Module {
  explicit DdppoNetImpl(const PolicyShape& shape);
  /// Packed frames (N x 4 x S x S, uint8) -> N x embedding.
  torch::Tensor encode(const torch::Tensor& frames);
  /// One step of B envs: frame and goal embeddings (B x E), previous-action
  /// tokens (B, int64), GRU state h (B x hidden; replaced by the new one) ->
  /// action logits (B x 4) and values (B).
  std::pair<torch::Tensor, torch::Tensor> step(const torch::Tensor& frame, const torch::Tensor& goal,
                                               const torch::Tensor& previous, torch::Tensor& h);
  /// T steps of N envs from state h0 (N x hidden): embeddings T x N x E,
  /// tokens T x N, masks T x N (0 where an episode starts: the state is
  /// zeroed before that step) -> logits T x N x 4 and values T x N.
  std::pair<torch::Tensor, torch::Tensor> unroll(const torch::Tensor& frames, const torch::Tensor& goals,
                                                 const torch::Tensor& previous, const torch::Tensor& masks,
                                                 torch::Tensor h0);

  PolicyShape shape;
  torch::nn::Sequential cnn{nullptr};
  torch::nn::Linear project{nullptr}, fuse{nullptr}, actor{nullptr}, critic{nullptr};
  torch::nn::Embedding action{nullptr};
  torch::nn::GRUCell gru{nullptr};
};
TORCH_MODULE(DdppoNet);

/// Network outputs -> the simulator's action.
sim::Action toAction(int64_t index);

}  // namespace navbench::ddppo
