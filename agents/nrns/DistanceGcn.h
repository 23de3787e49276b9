#pragma once
// NRNS's distance network: a graph of explored and ghost nodes in, each
// ghost's predicted closeness to the goal out. libtorch has no graph layers,
// so the two kinds used are written here, each a few lines:
//  - CGConv (Xie & Grossman's crystal-graph convolution, as PyTorch
//    Geometric's CGConv with batch norm): for each node i,
//      x_i' = x_i + BN( sum over edges j->i of
//                       sigmoid(z_ij W_f + b_f) * softplus(z_ij W_s + b_s) ),
//    z_ij = [x_i, x_j, e_ij];
//  - GCNConv (Kipf & Welling): X' = D^-1/2 (A + I) D^-1/2 X W + b, with A the
//    graph's edges (j->i adds A_ij) and D the degree of A + I.
// Layout as NRNS's "v2" model: 2 x CGConv(F, edge E) -> GCNConv F->256 ->
// GCNConv 256->256 (ReLU and dropout 0.5 after each), then a head on
// [node 256 || goal F] -> 512 -> 1. Torch code: built into the torch plugin only.
#include <torch/nn.h>

namespace navbench::nrns {

struct CgConvImpl : torch::nn::Module {
  CgConvImpl(int64_t channels, int64_t edge_dim);
  /// x (N x C), edges (2 x E, int64: row 0 sources j, row 1 targets i),
  /// edge_attr (E x edge_dim) -> N x C.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& edges, const torch::Tensor& edge_attr);
  torch::nn::Linear gate{nullptr}, core{nullptr};
  torch::nn::BatchNorm1d norm{nullptr};
};
TORCH_MODULE(CgConv);

struct GcnConvImpl : torch::nn::Module {
  GcnConvImpl(int64_t in, int64_t out);
  /// x (N x in), edges (2 x E, int64) -> N x out.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& edges);
  torch::nn::Linear weight{nullptr};  ///< X W (no bias: it is added after the propagation)
  torch::Tensor bias;
};
TORCH_MODULE(GcnConv);

struct DistanceGcnImpl : torch::nn::Module {
  DistanceGcnImpl(int64_t feature_dim, int64_t edge_dim, int64_t hidden = 256);
  /// Node features (N x F), edges (2 x E), edge features (E x edge_dim), the
  /// goal's feature (F, or N x F: each node's own graph's goal, for batches
  /// of graphs) -> one score a node (N): NRNS's label is
  /// 1 - min(d^2, 10) / 10 for the node's distance d to the goal.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& edges, const torch::Tensor& edge_attr,
                        const torch::Tensor& goal);
  CgConv conv1{nullptr}, conv2{nullptr};
  GcnConv gcn1{nullptr}, gcn2{nullptr};
  torch::nn::Linear head1{nullptr}, head2{nullptr};
  torch::nn::Dropout dropout{nullptr};
};
TORCH_MODULE(DistanceGcn);

}  // namespace navbench::nrns
