// SMoG and MoCo pieces on tiny tensors checked by hand, and the positive
// pair batches SMoG and MoCo train on.
#include "learn/Contrastive.h"
#include "agents/feudalnav/train/HlmTraining.h"
#include "core/Error.h"
#include "learn/TorchThreads.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace navbench::learn {
namespace {

torch::Tensor rows(std::vector<std::vector<float>> v) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(v.size()), static_cast<int64_t>(v[0].size())});
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t j = 0; j < v[i].size(); ++j) t[static_cast<int64_t>(i)][static_cast<int64_t>(j)] = v[i][j];
  return t;
}

class Contrastive : public ::testing::Test {
 protected:
  void SetUp() override { learn::configureTorchThreads(1); }
};

TEST_F(Contrastive, AssignmentIsTheGroupOfHighestCosine) {
  // Row 2 is nearly -x: cos -0.995 with group 0, +0.0995 with group 1.
  const torch::Tensor a = assignGroups(rows({{1, 0}, {0, 2}, {-1, 0.1f}}), rows({{1, 0}, {0, 1}}));
  EXPECT_EQ(a[0].item<int64_t>(), 0);
  EXPECT_EQ(a[1].item<int64_t>(), 1);
  EXPECT_EQ(a[2].item<int64_t>(), 1);
}

TEST_F(Contrastive, GroupUpdateMovesGroupsTowardsTheirMembersMeansOnly) {
  // Normalised z: (1,0) -> group 0; (0,1) -> group 1; (0,-1) -> group 0
  // (cos 0 beats -1 and -0.8). Group 0's mean (0.5,-0.5), group 1's (0,1),
  // group 2 has none. beta 0.5: (0.75,-0.25), (0,1), (0.6,0.8) unchanged.
  const torch::Tensor g = updatedGroups(rows({{1, 0}, {0, 1}, {0.6f, 0.8f}}), rows({{2, 0}, {0, 3}, {0, -1}}), 0.5);
  const std::vector<std::vector<float>> want = {{0.75f, -0.25f}, {0, 1}, {0.6f, 0.8f}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(g[i][j].item<float>(), want[i][j], 1e-6) << i << "," << j;
  EXPECT_FALSE(g.requires_grad());
}

TEST_F(Contrastive, SmogLossIsTheGroupCrossEntropyAndOnlyTheOnlineSideLearns) {
  // logits (cos / tau) = (2, 0), target group 1: log(1 + e^2).
  torch::Tensor p = rows({{3, 0}}).requires_grad_(true);
  torch::Tensor groups = rows({{1, 0}, {0, 1}}).requires_grad_(true);
  const torch::Tensor loss = smogLoss(p, groups, torch::tensor({int64_t{1}}), 0.5);
  EXPECT_NEAR(loss.item<double>(), std::log(1.0 + std::exp(2.0)), 1e-6);
  loss.backward();
  ASSERT_TRUE(p.grad().defined());
  EXPECT_GT(p.grad().abs().sum().item<float>(), 0.0f);
  EXPECT_FALSE(groups.grad().defined());  // the groups are detached
}

TEST_F(Contrastive, BatchInfoNceTakesTheOtherRowsAsNegatives) {
  // q = (2,0), (0,1); k = (1,0), (0,3), normalised: cosines [[1,0],[0,1]].
  // tau 0.5: each row's logits (2, 0) with the positive first:
  // log(1 + e^-2) for both, and the keys get no gradient.
  torch::Tensor q = rows({{2, 0}, {0, 1}}).requires_grad_(true);
  torch::Tensor k = rows({{1, 0}, {0, 3}}).requires_grad_(true);
  const torch::Tensor loss = batchInfoNce(q, k, 0.5);
  EXPECT_NEAR(loss.item<double>(), std::log(1.0 + std::exp(-2.0)), 1e-6);
  loss.backward();
  EXPECT_GT(q.grad().abs().sum().item<float>(), 0.0f);
  EXPECT_FALSE(k.grad().defined());
  // Swapped keys: each positive is now the orthogonal one: log(1 + e^2).
  EXPECT_NEAR(batchInfoNce(q.detach(), rows({{0, 3}, {1, 0}}), 0.5).item<double>(), std::log(1.0 + std::exp(2.0)), 1e-6);
}

TEST_F(Contrastive, MocoLossIsInfoNceAgainstTheQueue) {
  // Positive logit cos(q, k) = 0, one negative at cos 1, tau 1: log(1 + e).
  const torch::Tensor loss = mocoLoss(rows({{2, 0}}), rows({{0, 5}}), rows({{1, 0}}), 1.0);
  EXPECT_NEAR(loss.item<double>(), std::log(1.0 + std::exp(1.0)), 1e-6);
  // Each query its own key (logit 10); negatives at cos -1 and 0 (-10, 0),
  // tau 0.1: log(1 + e^-20 + e^-10) for both.
  EXPECT_NEAR(mocoLoss(rows({{1, 0}, {0, 1}}), rows({{1, 0}, {0, 1}}), rows({{-1, 0}, {0, -1}}), 0.1).item<double>(),
              std::log(1.0 + std::exp(-20.0) + std::exp(-10.0)), 1e-7);  // float32
}

TEST_F(Contrastive, SphericalKMeansFindsTwoSeparatedDirections) {
  torch::manual_seed(0);
  const torch::Tensor x = torch::cat({rows({{1, 0}}).repeat({20, 1}) + 0.05 * torch::randn({20, 2}),
                                      rows({{0, 1}}).repeat({20, 1}) + 0.05 * torch::randn({20, 2})});
  const torch::Tensor c = sphericalKMeans(x, 2, 10);
  const torch::Tensor nearest = std::get<0>(torch::mm(c, rows({{1, 0}, {0, 1}}).t()).max(0));  // per axis
  EXPECT_GT(nearest[0].item<float>(), 0.99f);
  EXPECT_GT(nearest[1].item<float>(), 0.99f);
  EXPECT_THROW(sphericalKMeans(x, 41), Error);
}

TEST_F(Contrastive, MomentumBranchFollowsTheOnlineOne) {
  torch::manual_seed(1);
  ContrastiveConfig cfg;
  cfg.encoder = learn::ResNetConfig{3, 4, 0};
  cfg.hidden = 16;
  cfg.dimension = 8;
  ContrastiveNet net(cfg);
  const torch::Tensor w = net->projector->parameters()[0], mw = net->momentum_projector->parameters()[0];
  EXPECT_TRUE(torch::equal(w, mw));  // copied at construction
  EXPECT_FALSE(mw.requires_grad());
  const torch::Tensor before = mw.clone();
  {
    torch::NoGradGuard no_grad;
    w.add_(1.0);
  }
  net->momentumUpdate(0.75);  // xi <- 0.75 xi + 0.25 (xi + 1)
  EXPECT_TRUE(torch::allclose(mw, before + 0.25, 1e-6, 1e-6));
  net->eval();
  const torch::Tensor f = net->feature(torch::rand({2, 3, 32, 32}));
  EXPECT_EQ(f.size(1), 8);
  EXPECT_NEAR(f[0].norm().item<float>(), 1.0f, 1e-5);
}

TEST_F(Contrastive, SmogStateKeepsTheLastFeaturesInItsBank) {
  SmogState s(2, 2, 3);
  s->remember(rows({{1, 0}, {0, 1}}));
  EXPECT_EQ(s->bankRows().size(0), 2);
  s->remember(rows({{2, 2}, {3, 3}}));  // wraps: the oldest row goes
  EXPECT_EQ(s->bankRows().size(0), 3);
  EXPECT_FLOAT_EQ(s->bank[0][0].item<float>(), 3.0f);
  EXPECT_FLOAT_EQ(s->bank[1][1].item<float>(), 1.0f);
  EXPECT_THROW(SmogState(4, 2, 3), Error);  // a bank smaller than the groups
}

TEST(TemporalRuns, WindowsOfConsecutiveTrainingDecisionsPerTrajectory) {
  // Trajectory 0: decisions 0-6; trajectory 1: 7-9, of which 8 is held out.
  const std::vector<size_t> trajectory_of = {0, 0, 0, 0, 0, 0, 0, 1, 1, 1};
  const std::vector<char> train = {1, 1, 1, 1, 1, 1, 1, 1, 0, 1};
  const std::vector<std::vector<size_t>> want = {{0, 1, 2}, {3, 4, 5}, {7, 9}};  // {6} alone is dropped
  EXPECT_EQ(feudalnav::temporalRuns(trajectory_of, train, 3), want);
  // Windows of 2: 6 is alone, 7-8 keeps only 7, 9 is alone.
  const std::vector<std::vector<size_t>> twos = {{0, 1}, {2, 3}, {4, 5}};
  EXPECT_EQ(feudalnav::temporalRuns(trajectory_of, train, 2), twos);
  EXPECT_THROW(feudalnav::temporalRuns(trajectory_of, train, 1), Error);
}

TEST(PairBatches, EveryMemberIsAnAnchorOnceBesideAnotherMemberOfItsCluster) {
  const std::vector<std::vector<size_t>> clusters = {{0, 1, 2, 3, 4}, {5, 6}, {7, 8, 9}, {10, 11}};
  std::map<size_t, size_t> cluster_of;
  for (size_t c = 0; c < clusters.size(); ++c)
    for (size_t m : clusters[c]) cluster_of[m] = c;
  std::mt19937_64 rng(3);
  const auto batches = feudalnav::planPairBatches(clusters, 3, rng);
  std::multiset<size_t> anchors;
  for (const auto& b : batches) {
    ASSERT_EQ(b.size() % 2, 0u);
    const size_t n = b.size() / 2;
    EXPECT_GE(n, 2u);
    EXPECT_LE(n, 3u);
    std::set<size_t> seen;
    for (size_t k = 0; k < n; ++k) {
      anchors.insert(b[k]);
      EXPECT_NE(b[k], b[n + k]);
      EXPECT_EQ(cluster_of.at(b[k]), cluster_of.at(b[n + k]));
      seen.insert(cluster_of.at(b[k]));
    }
    EXPECT_EQ(seen.size(), n) << "a batch repeats a cluster";
  }
  // 12 anchors; batches of distinct clusters can leave a few of the big one out.
  EXPECT_GE(anchors.size(), 9u);
  for (size_t a : anchors) EXPECT_EQ(anchors.count(a), 1u);
  std::mt19937_64 again(3);
  EXPECT_EQ(feudalnav::planPairBatches(clusters, 3, again), batches);  // seeded
  EXPECT_THROW(feudalnav::planPairBatches(clusters, 1, rng), Error);
}

}  // namespace
}  // namespace navbench::learn
