// The distance network's samples from a walk, by hand.
#include "agents/nrns/train/NrnsSamples.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace navbench;
using V = Eigen::Vector3f;

TEST(NrnsSamples, EachPrefixWithItsLastNodesGhostsLabelledByTheirWalkToTheGoal) {
  // Three nodes 1 m apart along -z; the goal at (0, 0, -4). Node 0 has a
  // valid ghost ahead and an invalid one left, node 1 none, node 2 one ahead
  // and one right. Straight-line walking distances (an open room).
  const V goal(0, 0, -4);
  const auto ghost = [](float deg, bool valid) {
    nrns::Ghost g;
    g.angle_rad = sim::degToRad(deg);
    g.valid = valid;
    return g;
  };
  std::vector<nrns::WalkNode> walk(3);
  for (int i = 0; i < 3; ++i) {
    walk[i].pose.position = V(0, 0, -1.0f * i);
    walk[i].true_pose = walk[i].pose;
    walk[i].feature = {static_cast<float>(i)};
  }
  walk[0].ghosts = {ghost(0, true), ghost(90, false)};
  walk[2].ghosts = {ghost(0, true), ghost(-90, true)};
  const auto distance = [&](const V& p) { return static_cast<double>((p - goal).norm()); };
  const std::vector<nrns::GraphSample> s = nrns::walkSamples(walk, distance);
  ASSERT_EQ(s.size(), 2u);  // node 1's prefix has no ghost
  // Prefix {0}: the ghost at (0, 0, -1), 3 m from the goal: 1 - 9/10.
  EXPECT_EQ(s[0].graph.explored, 1u);
  ASSERT_EQ(s[0].labels.size(), 1u);
  EXPECT_NEAR(s[0].labels[0], 0.1f, 1e-5f);
  // Prefix {0, 1, 2}: ghosts of node 2 only: ahead (0, 0, -3), 1 m: 0.9;
  // right (1, 0, -2), sqrt(5) m: 1 - 5/10.
  EXPECT_EQ(s[1].graph.explored, 3u);
  EXPECT_EQ(s[1].graph.nodes, 5u);
  ASSERT_EQ(s[1].labels.size(), 2u);
  EXPECT_NEAR(s[1].labels[0], 0.9f, 1e-5f);
  EXPECT_NEAR(s[1].labels[1], 0.5f, 1e-5f);
  // Odometry that misplaces node 2 moves its ghosts in the graph, not in
  // the labels: they score where the ghosts truly lie.
  std::vector<nrns::WalkNode> drifted = walk;
  drifted[2].pose.position += V(0.3f, 0, 0.2f);
  const std::vector<nrns::GraphSample> d = nrns::walkSamples(drifted, distance);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[1].labels, s[1].labels);
  EXPECT_NE(d[1].graph.edge_attr, s[1].graph.edge_attr);
  // An unreachable ghost scores 0.
  const auto walls = [](const V&) { return std::numeric_limits<double>::infinity(); };
  EXPECT_EQ(nrns::walkSamples(walk, walls)[0].labels[0], 0.0f);
}
