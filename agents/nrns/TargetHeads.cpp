#include "agents/nrns/TargetHeads.h"

#include "core/Error.h"

namespace navbench::nrns {

namespace {

void requirePair(const torch::Tensor& a, const torch::Tensor& b, int64_t dim) {
  if (a.dim() != 2 || b.sizes() != a.sizes() || a.size(1) != dim)
    fail("NRNS heads: current and goal features must both be B x {}", dim);
}

}  // namespace

SwitchMlpImpl::SwitchMlpImpl(int64_t f) {
  hidden = register_module("hidden", torch::nn::Linear(2 * f, 512));
  switch_head = register_module("switch_head", torch::nn::Linear(512, 1));
  distance_head = register_module("distance_head", torch::nn::Linear(512, 1));
  bearing_head = register_module("bearing_head", torch::nn::Linear(512, 2));
  dropout = register_module("dropout", torch::nn::Dropout(0.5));
}

SwitchOutput SwitchMlpImpl::forward(const torch::Tensor& current, const torch::Tensor& goal) {
  requirePair(current, goal, hidden->options.in_features() / 2);
  const torch::Tensor h = dropout->forward(torch::relu(hidden->forward(torch::cat({current, goal}, 1))));
  SwitchOutput o;
  o.switch_logit = switch_head->forward(h).squeeze(1);
  o.closeness = torch::sigmoid(distance_head->forward(h)).squeeze(1);
  o.bearing = bearing_head->forward(h);
  return o;
}

GoalMlpImpl::GoalMlpImpl(int64_t f) {
  shared = register_module("shared", torch::nn::Linear(f, 512));
  fc1 = register_module("fc1", torch::nn::Linear(512, 512));
  fc2 = register_module("fc2", torch::nn::Linear(512, 256));
  out = register_module("out", torch::nn::Linear(256, 2));
  dropout = register_module("dropout", torch::nn::Dropout(0.5));
}

torch::Tensor GoalMlpImpl::forward(const torch::Tensor& current, const torch::Tensor& goal) {
  requirePair(current, goal, shared->options.in_features());
  const torch::Tensor d = torch::relu(shared->forward(current)) - torch::relu(shared->forward(goal));
  torch::Tensor h = torch::relu(fc1->forward(d));
  h = dropout->forward(torch::relu(fc2->forward(h)));
  return out->forward(h);
}

}  // namespace navbench::nrns
