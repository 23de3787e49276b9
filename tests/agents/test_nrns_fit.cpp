// NRNS's graph batches by hand, and the distance network learning scores on
// synthetic walks where features tell where a node is.
#include "agents/nrns/train/NrnsFit.h"
#include "agents/nrns/train/NrnsLabels.h"
#include "core/Error.h"
#include "core/SeededRng.h"

#include <gtest/gtest.h>

using namespace navbench;
using V = Eigen::Vector3f;

namespace {

nrns::Ghost ghost(float deg) {
  nrns::Ghost g;
  g.angle_rad = sim::degToRad(deg);
  g.valid = true;
  return g;
}

/// A straight walk of `nodes` nodes from (x, z) heading `yaw`, each node's
/// feature its position, every node with ghosts at 0 and +-45 degrees.
std::vector<nrns::WalkNode> walk(float x, float z, float yaw, int nodes) {
  std::vector<nrns::WalkNode> w(static_cast<size_t>(nodes));
  for (int i = 0; i < nodes; ++i) {
    sim::Pose p;
    p.yaw = yaw;
    p.position = V(x, 0, z) + p.forward() * static_cast<float>(i);
    w[static_cast<size_t>(i)].pose = p;
    w[static_cast<size_t>(i)].feature = {p.position.x() / 4, p.position.z() / 4, 0.0f, 0.0f};
    w[static_cast<size_t>(i)].ghosts = {ghost(0), ghost(45), ghost(-45)};
  }
  return w;
}

}  // namespace

TEST(NrnsFit, BatchesOffsetEveryGraphsEdgesAndGhosts) {
  const auto near = [](const V&) { return 1.0; };
  std::vector<nrns::GraphSample> all = nrns::walkSamples(walk(0, 0, 0, 2), near);  // 2 prefixes
  ASSERT_EQ(all.size(), 2u);
  all[1].goal = 1;
  const std::vector<float> goals = {1, 1, 1, 1, 2, 2, 2, 2};
  const nrns::GraphBatch b = nrns::batchGraphs(all, {0, 1}, goals);
  // Graph 0: 1 explored + 3 ghosts; graph 1: 2 explored + 3 ghosts.
  EXPECT_EQ(b.x.size(0), 9);
  EXPECT_EQ(b.goal.size(0), 9);
  EXPECT_FLOAT_EQ(b.goal[0][0].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(b.goal[8][0].item<float>(), 2.0f);
  EXPECT_EQ(b.ghosts.sizes(), torch::IntArrayRef({6}));
  EXPECT_EQ(b.ghosts[0].item<int64_t>(), 1);
  EXPECT_EQ(b.ghosts[3].item<int64_t>(), 4 + 2);  // graph 1 starts at node 4; its ghosts after its 2 explored
  EXPECT_EQ(b.labels.size(0), 6);
  // Graph 1's edges are offset by 4: its first (explored 0 -> 1) is 4 -> 5.
  const int64_t graph0Edges = static_cast<int64_t>(all[0].graph.edge_from.size());
  EXPECT_EQ(b.edges[0][graph0Edges].item<int64_t>(), 4);
  EXPECT_EQ(b.edges[1][graph0Edges].item<int64_t>(), 5);
  EXPECT_EQ(b.edge_attr.size(0), b.edges.size(1));
  EXPECT_THROW(nrns::batchGraphs(all, {}, goals), Error);
  EXPECT_THROW(nrns::batchGraphs(all, {0, 1}, {1, 1, 1, 1}), Error);  // goal 1 missing
}

TEST(NrnsFit, TheDistanceNetworkLearnsScoresFromWalks) {
  // Walks in an open 8 m room towards random goals; each ghost's label is
  // distanceScore of its straight distance to its walk's goal, which the
  // network sees as the goal's feature (its position).
  SeededRng rng(4);
  std::vector<nrns::GraphSample> all;
  std::vector<float> goals;
  for (int w = 0; w < 40; ++w) {
    const V goal(rng.uniform(-4, 4), 0, rng.uniform(-4, 4));
    goals.insert(goals.end(), {goal.x() / 4, goal.z() / 4, 0.0f, 0.0f});
    const auto distance = [&](const V& p) { return static_cast<double>((p - goal).norm()); };
    for (nrns::GraphSample& s : nrns::walkSamples(walk(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3), 3), distance)) {
      s.goal = static_cast<size_t>(w);
      all.push_back(std::move(s));
    }
  }
  torch::manual_seed(0);
  nrns::DistanceGcn net(4, 16, 32);
  torch::optim::Adam adam(net->parameters(), 3e-3);
  std::vector<size_t> everything(all.size());
  for (size_t i = 0; i < all.size(); ++i) everything[i] = i;
  const nrns::GraphBatch whole = nrns::batchGraphs(all, everything, goals);
  const double baseline = whole.labels.var(false).item<double>();  // a constant's best MSE
  for (int it = 0; it < 1500; ++it) {
    std::vector<size_t> pick;
    for (int k = 0; k < 8; ++k) pick.push_back(static_cast<size_t>(rng.range(0, static_cast<int>(all.size()) - 1)));
    const torch::Tensor loss = nrns::ghostLoss(net, nrns::batchGraphs(all, pick, goals));
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  net->eval();
  torch::NoGradGuard off;
  const double fitted = nrns::ghostLoss(net, whole).item<double>();
  EXPECT_LT(fitted, 0.5 * baseline) << "fitted " << fitted << " against a constant's " << baseline;
}
