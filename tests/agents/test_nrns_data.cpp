// NRNS's training data from the quick shortest-path set: walk nodes on the
// walks' own poses with their features, ghosts from rendered depth, graph
// samples labelled by each home's geodesic, and view-goal pairs.
#include "agents/nrns/train/NrnsData.h"
#include "core/Error.h"
#include "core/Hash.h"
#include "scenes/MeshLoader.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace navbench;
namespace fs = std::filesystem;

namespace {

const fs::path kData = NAVBENCH_DEMOS_DATA;

std::map<std::string, demos::FrameScene> homes() {
  std::map<std::string, demos::FrameScene> out;
  for (const auto& e : fs::directory_iterator(kData / "homes")) {
    if (e.path().extension() != ".glb") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    out[e.path().filename().string()] = {fmt::format("{:016x}", fnv1a(s.str())),
                                         std::make_shared<const sim::Scene>(scenes::loadScene(e.path().string()))};
  }
  return out;
}

}  // namespace

TEST(NrnsData, WalksGhostsGraphsAndPairsFromAShortestPathSet) {
  const demos::DemoFrames data(demos::DemoFrames::readSet((kData / "shortest").string()), homes());
  ASSERT_GT(data.trajectories().size(), 3u);
  std::vector<float> features(data.size());
  for (size_t i = 0; i < data.size(); ++i) features[i] = static_cast<float>(i);  // a decision's feature: its index
  nrns::WalkDataConfig c;
  c.depth_width = 80;
  c.depth_height = 60;
  const auto walks = nrns::walkNodes(data, features, 1, c);
  ASSERT_EQ(walks.size(), data.trajectories().size());
  size_t first = 0, valid = 0, invalid = 0;
  for (size_t k = 0; k < walks.size(); ++k) {
    const demos::Trajectory& t = data.trajectories()[k];
    const std::vector<size_t> steps = nrns::nodeSteps(t.decisions.size(), c.node_every);
    ASSERT_EQ(walks[k].size(), steps.size());
    for (size_t n = 0; n < steps.size(); ++n) {
      EXPECT_EQ(walks[k][n].pose.position, t.decisions[steps[n]].pose.position);  // no odometry noise
      EXPECT_EQ(walks[k][n].true_pose.position, t.decisions[steps[n]].pose.position);
      EXPECT_EQ(walks[k][n].feature, std::vector<float>({static_cast<float>(first + steps[n])}));
      ASSERT_EQ(walks[k][n].ghosts.size(), 10u);  // nine directions and the turn-around
      for (const nrns::Ghost& g : walks[k][n].ghosts) (g.valid ? valid : invalid)++;
    }
    first += t.decisions.size();
  }
  EXPECT_GT(valid, 0u);
  EXPECT_GT(invalid, 0u);  // homes have walls

  const auto geodesics = nrns::homeGeodesics(data);
  const std::vector<nrns::GraphSample> graphs = nrns::graphSamples(data, walks, geodesics);
  ASSERT_FALSE(graphs.empty());
  float best = 0.0f;
  for (const nrns::GraphSample& s : graphs) {
    ASSERT_LT(s.goal, walks.size());
    ASSERT_EQ(s.labels.size(), s.graph.ghost_of_node.size());
    for (float l : s.labels) {
      ASSERT_GE(l, 0.0f);
      ASSERT_LE(l, 1.0f);
      best = std::max(best, l);
    }
  }
  EXPECT_GT(best, 0.8f);  // a ghost of a walk's last node, about 1 m from its goal

  const std::vector<nrns::PairSample> pairs = nrns::pairSamples(data, geodesics);
  size_t near = 0;
  for (const nrns::PairSample& p : pairs) {
    ASSERT_LT(p.decision, data.size());
    near += p.label.near ? 1 : 0;
  }
  EXPECT_GT(near, 0u);
  EXPECT_LT(near, pairs.size());
  EXPECT_THROW(nrns::walkNodes(data, std::vector<float>(3), 1, c), Error);

  // Pairs within walks: the goal pairs, then each view with every later
  // view of its walk, labelled by where that view stood.
  const std::vector<nrns::PairSample> within = nrns::walkPairs(data, geodesics);
  ASSERT_GT(within.size(), pairs.size());
  size_t firsts = 0, near_within = 0;
  for (size_t k = 0; k < data.trajectories().size(); ++k) {
    for (size_t i = pairs.size(); i < within.size(); ++i) {
      const nrns::PairSample& w = within[i];
      if (w.trajectory != k) continue;
      ASSERT_GT(w.goal_decision, w.decision);
      ASSERT_LT(w.goal_decision, firsts + data.trajectories()[k].decisions.size());
      EXPECT_EQ((w.goal_decision - w.decision) % 5, 0u);
      const sim::Pose& a = data.decision(w.decision).pose;
      const sim::Pose& b = data.decision(w.goal_decision).pose;
      EXPECT_NEAR(w.label.rho, std::hypot(b.position.x() - a.position.x(), b.position.z() - a.position.z()), 1e-4f);
      near_within += w.label.near ? 1 : 0;
    }
    firsts += data.trajectories()[k].decisions.size();
  }
  for (size_t i = 0; i < pairs.size(); ++i) EXPECT_EQ(within[i].goal_decision, nrns::PairSample::kWalkGoal);
  EXPECT_GT(near_within, 0u);

  // With odometry noise the graph's poses drift from the true ones, which
  // the labels keep; a walk starts where it truly is, and the seed decides.
  c.pose_noise.position_std_m = 0.05f;
  const auto noisy = nrns::walkNodes(data, features, 1, c), again = nrns::walkNodes(data, features, 1, c);
  size_t moved = 0, nodes = 0;
  for (size_t k = 0; k < walks.size(); ++k) {
    EXPECT_EQ(noisy[k][0].pose.position, walks[k][0].pose.position);
    for (size_t n = 0; n < walks[k].size(); ++n, ++nodes) {
      EXPECT_EQ(noisy[k][n].true_pose.position, walks[k][n].true_pose.position);
      EXPECT_EQ(noisy[k][n].pose.position, again[k][n].pose.position);
      moved += noisy[k][n].pose.position != walks[k][n].pose.position;
    }
  }
  EXPECT_GE(moved + walks.size(), nodes);  // every node but the first of each walk
}
