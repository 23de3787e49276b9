#pragma once
// The HLM's latent space, learned contrastively (FeudalNav §3): SMoG
// (Pang et al. 2022, synchronous momentum grouping) and, as the paper's
// baseline, MoCo (He et al. 2020, instance contrast with a momentum queue).
// Both see the same positives: two different frames of one keypoint
// cluster, no augmentations. Torch header (the plugin's code only).
//
// SMoG step, with online z = g(f(x)), p = q(z) and momentum z' = g'(f'(x')):
//  1. a_i = argmax_k cos(z'_i, c_k), with the groups before this step;
//  2. groups updated without gradient: c_k <- beta c_k + (1 - beta) mean of
//     the (L2-normalised) online z_i whose nearest group is k;
//  3. loss = cross-entropy of softmax_k(cos(p_i, c_k) / tau) against a_i,
//     with the updated groups detached;
//  4. every `reinit_every` iterations the groups are reset to spherical
//     k-means centroids of a memory bank of the last online z, and the
//     momentum branch to the online one.
#include "learn/ResNet.h"

#include <torch/torch.h>

namespace navbench::learn {

/// a_i = argmax_k cos(z_i, c_k): z is B x D, groups K x D; returns B int64.
torch::Tensor assignGroups(const torch::Tensor& z, const torch::Tensor& groups);

/// The synchronous group update: groups with members move towards the mean
/// of their members' normalised z, c_k <- beta c_k + (1 - beta) mean; the
/// others stay. Returns the new K x D groups (no gradient).
torch::Tensor updatedGroups(const torch::Tensor& groups, const torch::Tensor& z, double beta);

/// -(1/B) sum_i log softmax_k(cos(p_i, c_k) / tau)[a_i].
torch::Tensor smogLoss(const torch::Tensor& p, const torch::Tensor& groups, const torch::Tensor& assignments,
                       double tau);

/// InfoNCE: q and k B x D (normalised here), queue Q x D of normalised
/// negatives; the positive of q_i is k_i. tau the temperature.
torch::Tensor mocoLoss(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& queue, double tau);

/// InfoNCE within a batch: q and k B x D (normalised here); the positive of
/// q_i is k_i, the other rows of k its negatives. tau the temperature.
torch::Tensor batchInfoNce(const torch::Tensor& q, const torch::Tensor& k, double tau);

/// Spherical k-means of the rows of x (N x D, N >= k): k normalised
/// centroids after `iterations` rounds, started from k distinct rows drawn
/// with torch's generator. An empty cluster keeps its previous centroid.
torch::Tensor sphericalKMeans(const torch::Tensor& x, int k, int iterations = 10);

struct ContrastiveConfig {
  learn::ResNetConfig encoder{3, 64, 0};
  int hidden = 2048;         ///< projector and predictor hidden width
  int dimension = 128;       ///< the feature
  bool predictor = true;     ///< SMoG has one; MoCo does not
};

/// Online encoder, projector (Linear-BN-ReLU-Linear-BN without affine) and
/// optional predictor (Linear-BN-ReLU-Linear); a momentum copy of encoder
/// and projector. Everything, buffers included, lives in the state dict.
struct ContrastiveNetImpl : torch::nn::Module {
  explicit ContrastiveNetImpl(const ContrastiveConfig& config);
  /// Online projector output (not normalised), B x dimension.
  torch::Tensor project(const torch::Tensor& x);
  torch::Tensor predict(const torch::Tensor& z) { return predictor->forward(z); }
  /// Momentum branch, no gradient.
  torch::Tensor momentumProject(const torch::Tensor& x);
  /// xi <- m xi + (1 - m) theta (parameters and BN statistics).
  void momentumUpdate(double m);
  void copyToMomentum() { momentumUpdate(0.0); }
  /// The latent feature: normalised online projector output (eval mode).
  torch::Tensor feature(const torch::Tensor& x) { return torch::nn::functional::normalize(project(x),
      torch::nn::functional::NormalizeFuncOptions().dim(1)); }

  ContrastiveConfig config;
  learn::ResNet18 encoder{nullptr}, momentum_encoder{nullptr};
  torch::nn::Sequential projector{nullptr}, momentum_projector{nullptr}, predictor{nullptr};
};
TORCH_MODULE(ContrastiveNet);

/// SMoG's groups and memory bank, as module buffers (so a checkpoint keeps them).
struct SmogStateImpl : torch::nn::Module {
  SmogStateImpl(int groups, int dimension, int bank_size);
  /// Appends rows of z (detached) to the ring bank.
  void remember(const torch::Tensor& z);
  /// The bank's filled rows.
  torch::Tensor bankRows() const;
  torch::Tensor groups, bank, filled, cursor, iteration;  // filled/cursor/iteration: int64 scalars
};
TORCH_MODULE(SmogState);

/// MoCo's negatives queue, as module buffers.
struct MocoQueueImpl : torch::nn::Module {
  MocoQueueImpl(int size, int dimension);
  void push(const torch::Tensor& k);  ///< k normalised, B x D; oldest overwritten
  torch::Tensor queue, cursor, iteration;
};
TORCH_MODULE(MocoQueue);

}  // namespace navbench::learn
