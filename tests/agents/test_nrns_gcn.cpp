// NRNS's graph layers against values worked out by hand and against the
// dense-matrix form of each update rule.
#include "agents/nrns/DistanceGcn.h"
#include "agents/nrns/TargetHeads.h"
#include "core/Error.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

using namespace navbench;

namespace {

torch::Tensor edgeList(std::initializer_list<std::pair<int64_t, int64_t>> e) {
  torch::Tensor t = torch::empty({2, static_cast<int64_t>(e.size())}, torch::kLong);
  int64_t k = 0;
  for (const auto& [from, to] : e) {
    t[0][k] = from;
    t[1][k++] = to;
  }
  return t;
}

}  // namespace

TEST(NrnsGcn, GcnConvOnTwoNodesByHand) {
  // One edge 0 -> 1, one channel, weight 1, no bias, x = (1, 2). With self
  // loops node 0 has degree 1, node 1 degree 2: out_0 = 1 / sqrt(1 * 1) * 1,
  // out_1 = 1 / sqrt(2 * 1) * 1 + 1 / sqrt(2 * 2) * 2 = 0.7071 + 1.
  nrns::GcnConv conv(1, 1);
  torch::NoGradGuard off;
  conv->weight->weight.fill_(1.0);
  const torch::Tensor out = conv->forward(torch::tensor({{1.0f}, {2.0f}}), edgeList({{0, 1}}));
  EXPECT_NEAR(out[0][0].item<float>(), 1.0f, 1e-6f);
  EXPECT_NEAR(out[1][0].item<float>(), 1.0f + 1.0f / std::sqrt(2.0f), 1e-6f);
}

TEST(NrnsGcn, GcnConvIsTheNormalisedAdjacencyProduct) {
  torch::manual_seed(3);
  nrns::GcnConv conv(4, 3);
  torch::NoGradGuard off;
  conv->bias.uniform_(-1, 1);
  const torch::Tensor x = torch::randn({4, 4});
  const torch::Tensor edges = edgeList({{0, 1}, {1, 0}, {1, 2}, {3, 2}, {2, 3}});
  torch::Tensor a = torch::eye(4);
  for (int64_t k = 0; k < edges.size(1); ++k) a[edges[1][k].item<int64_t>()][edges[0][k].item<int64_t>()] += 1;
  const torch::Tensor dInv = a.sum(1).rsqrt().diag();
  const torch::Tensor dense = dInv.mm(a).mm(dInv).mm(x.mm(conv->weight->weight.t())) + conv->bias;
  EXPECT_TRUE(torch::allclose(conv->forward(x, edges), dense, 1e-5, 1e-6));
}

TEST(NrnsGcn, CgConvSumsGatedMessagesIntoEachTarget) {
  torch::manual_seed(5);
  nrns::CgConv conv(3, 2);
  conv->eval();  // batch norm with its initial statistics: x / sqrt(1 + eps)
  torch::NoGradGuard off;
  const torch::Tensor x = torch::randn({3, 3});
  const torch::Tensor edges = edgeList({{0, 1}, {2, 1}, {1, 0}});
  const torch::Tensor e = torch::randn({3, 2});
  torch::Tensor expected = x.clone();
  for (int64_t k = 0; k < 3; ++k) {
    const int64_t j = edges[0][k].item<int64_t>(), i = edges[1][k].item<int64_t>();
    const torch::Tensor z = torch::cat({x[i], x[j], e[k]});
    const torch::Tensor gate = torch::sigmoid(conv->gate->weight.mv(z) + conv->gate->bias);
    const torch::Tensor core = torch::softplus(conv->core->weight.mv(z) + conv->core->bias);
    expected[i] += gate * core / std::sqrt(1.0 + 1e-5);
  }
  EXPECT_TRUE(torch::allclose(conv->forward(x, edges, e), expected, 1e-5, 1e-6));
  // Node 2 receives no edge: it passes through unchanged.
  EXPECT_TRUE(torch::allclose(conv->forward(x, edges, e)[2], x[2]));
}

TEST(NrnsGcn, TheDistanceNetworkScoresEveryNodeAndLearns) {
  torch::manual_seed(1);
  nrns::DistanceGcn net(8, 16, 32);
  const torch::Tensor x = torch::randn({5, 8}), e = torch::randn({4, 16}), goal = torch::randn({8});
  const torch::Tensor edges = edgeList({{0, 1}, {1, 2}, {2, 3}, {2, 4}});
  const torch::Tensor target = torch::tensor({0.1f, 0.2f, 0.5f, 0.9f, 0.3f});
  torch::optim::Adam adam(net->parameters(), 1e-3);
  float first = 0, last = 0;
  for (int it = 0; it < 200; ++it) {
    const torch::Tensor loss = torch::mse_loss(net->forward(x, edges, e, goal), target);
    if (it == 0) first = loss.item<float>();
    last = loss.item<float>();
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  EXPECT_LT(last, 0.1f * first);  // it fits five targets: gradients reach every layer
  net->eval();
  EXPECT_EQ(net->forward(x, edges, e, goal).sizes(), torch::IntArrayRef({5}));
  EXPECT_THROW(net->forward(x, edgeList({{0, 7}}), torch::randn({1, 16}), goal), Error);
}

TEST(NrnsHeads, SwitchAndGoalHeadsLearnAToyGeometry) {
  // Features that encode a place's (x, z) plainly: the switch should fire when
  // the goal is within 1 m, and the goal head recover (rho, phi).
  torch::manual_seed(2);
  const int64_t f = 8, b = 256;
  const torch::Tensor here = torch::rand({b, 2}) * 4, there = torch::rand({b, 2}) * 4;
  const auto features = [&](const torch::Tensor& p) { return torch::cat({p, torch::zeros({p.size(0), f - 2})}, 1); };
  const torch::Tensor delta = there - here;
  const torch::Tensor rho = delta.norm(2, 1);
  const torch::Tensor near = (rho < 1.0).to(torch::kFloat);
  nrns::SwitchMlp sw(f);
  nrns::GoalMlp goal(f);
  torch::optim::Adam a(sw->parameters(), 3e-3), g(goal->parameters(), 3e-3);
  for (int it = 0; it < 400; ++it) {
    const nrns::SwitchOutput o = sw->forward(features(here), features(there));
    const torch::Tensor ls = torch::binary_cross_entropy_with_logits(o.switch_logit, near) +
                             torch::mse_loss(o.closeness, 1 - rho.clamp_max(3) / 3);
    a.zero_grad();
    ls.backward();
    a.step();
    const torch::Tensor lg = torch::smooth_l1_loss(goal->forward(features(here), features(there)).select(1, 0), rho);
    g.zero_grad();
    lg.backward();
    g.step();
  }
  sw->eval();
  goal->eval();
  torch::NoGradGuard off;
  const nrns::SwitchOutput o = sw->forward(features(here), features(there));
  const double accuracy = ((o.switch_logit > 0).to(torch::kFloat) == near).to(torch::kFloat).mean().item<double>();
  EXPECT_GT(accuracy, 0.85);
  const double rhoError = (goal->forward(features(here), features(there)).select(1, 0) - rho).abs().mean().item<double>();
  EXPECT_LT(rhoError, 0.4);  // of distances up to 5.7 m
  EXPECT_EQ(o.bearing.sizes(), torch::IntArrayRef({b, 2}));
  EXPECT_THROW(sw->forward(torch::zeros({2, f}), torch::zeros({3, f})), Error);
}
