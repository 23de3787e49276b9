#include "agents/nrns/DistanceGcn.h"

#include "core/Error.h"

namespace navbench::nrns {

namespace {

void requireEdges(const torch::Tensor& x, const torch::Tensor& edges) {
  if (x.dim() != 2) fail("NRNS GCN: node features must be N x F, got {} dimensions", x.dim());
  if (edges.dim() != 2 || edges.size(0) != 2 || edges.scalar_type() != torch::kLong)
    fail("NRNS GCN: edges must be a 2 x E int64 tensor");
  if (edges.numel() > 0 && (edges.min().item<int64_t>() < 0 || edges.max().item<int64_t>() >= x.size(0)))
    fail("NRNS GCN: an edge names a node outside 0..{}", x.size(0) - 1);
}

}  // namespace

CgConvImpl::CgConvImpl(int64_t channels, int64_t edge_dim) {
  gate = register_module("gate", torch::nn::Linear(2 * channels + edge_dim, channels));
  core = register_module("core", torch::nn::Linear(2 * channels + edge_dim, channels));
  norm = register_module("norm", torch::nn::BatchNorm1d(channels));
}

torch::Tensor CgConvImpl::forward(const torch::Tensor& x, const torch::Tensor& edges, const torch::Tensor& edge_attr) {
  requireEdges(x, edges);
  const torch::Tensor src = edges[0], dst = edges[1];
  const torch::Tensor z = torch::cat({x.index_select(0, dst), x.index_select(0, src), edge_attr}, 1);
  const torch::Tensor message = torch::sigmoid(gate->forward(z)) * torch::softplus(core->forward(z));
  const torch::Tensor summed = torch::zeros_like(x).index_add_(0, dst, message);
  return x + norm->forward(summed);
}

GcnConvImpl::GcnConvImpl(int64_t in, int64_t out) {
  weight = register_module("weight", torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(false)));
  bias = register_parameter("bias", torch::zeros({out}));
}

torch::Tensor GcnConvImpl::forward(const torch::Tensor& x, const torch::Tensor& edges) {
  requireEdges(x, edges);
  const int64_t n = x.size(0);
  // Self loops, then the symmetric normalisation by degree.
  const torch::Tensor self = torch::arange(n, edges.options());
  const torch::Tensor src = torch::cat({edges[0], self}), dst = torch::cat({edges[1], self});
  const torch::Tensor degree = torch::zeros({n}, x.options()).index_add_(0, dst, torch::ones({dst.size(0)}, x.options()));
  const torch::Tensor norm = degree.index_select(0, src).rsqrt() * degree.index_select(0, dst).rsqrt();
  const torch::Tensor h = weight->forward(x);
  const torch::Tensor out = torch::zeros({n, h.size(1)}, h.options()).index_add_(0, dst, h.index_select(0, src) * norm.unsqueeze(1));
  return out + bias;
}

DistanceGcnImpl::DistanceGcnImpl(int64_t feature_dim, int64_t edge_dim, int64_t hidden) {
  conv1 = register_module("conv1", CgConv(feature_dim, edge_dim));
  conv2 = register_module("conv2", CgConv(feature_dim, edge_dim));
  gcn1 = register_module("gcn1", GcnConv(feature_dim, hidden));
  gcn2 = register_module("gcn2", GcnConv(hidden, hidden));
  head1 = register_module("head1", torch::nn::Linear(hidden + feature_dim, 512));
  head2 = register_module("head2", torch::nn::Linear(512, 1));
  dropout = register_module("dropout", torch::nn::Dropout(0.5));
}

torch::Tensor DistanceGcnImpl::forward(const torch::Tensor& x, const torch::Tensor& edges,
                                       const torch::Tensor& edge_attr, const torch::Tensor& goal) {
  torch::Tensor h = conv1->forward(x, edges, edge_attr);
  h = conv2->forward(h, edges, edge_attr);
  h = dropout->forward(torch::relu(gcn1->forward(h, edges)));
  h = dropout->forward(torch::relu(gcn2->forward(h, edges)));
  if (!(goal.dim() == 1 || (goal.dim() == 2 && goal.size(0) == x.size(0))))
    fail("NRNS GCN: the goal must be F or N x F features, got {} dimensions", goal.dim());
  const torch::Tensor g = goal.dim() == 1 ? goal.reshape({1, -1}).expand({h.size(0), goal.numel()}) : goal;
  return head2->forward(torch::relu(head1->forward(torch::cat({h, g}, 1)))).squeeze(1);
}

}  // namespace navbench::nrns
