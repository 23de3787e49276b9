// The distance network's input built from a graph, by hand.
#include "agents/nrns/GraphTensors.h"
#include "core/Error.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace navbench;
using V = Eigen::Vector3f;

namespace {

sim::Pose at(float x, float z, float yaw = 0.0f) { return navbench::testing::floorPose(x, z, yaw); }

}  // namespace

TEST(NrnsGraphTensors, NodesEdgesAndTransformsByHand) {
  nrns::TopoGraph g;
  g.addExplored(at(0, 0), {1, 2});
  g.addExplored(at(0, -1), {3, 4});
  const size_t dead = g.addGhost(0, 0.5f, 1.0f);
  g.addGhost(1, sim::kPi / 2, 1.0f);  // 1 m left of node 1: (-1, 0, -1), heading +90 degrees
  g.dropGhost(dead);
  const nrns::GraphTensors t = nrns::graphTensors(g, 0.5f);
  EXPECT_EQ(t.explored, 2u);
  EXPECT_EQ(t.nodes, 3u);
  EXPECT_EQ(t.feature_dim, 2u);
  EXPECT_EQ(t.x, std::vector<float>({1, 2, 3, 4, 0.5f, 0.5f}));
  EXPECT_EQ(t.ghost_of_node, std::vector<size_t>({1}));
  // Edges: 0 -> 1 and 1 -> 0 (the walk's link), then node 1 <-> the ghost (node 2).
  EXPECT_EQ(t.edge_from, std::vector<int64_t>({0, 1, 1, 2}));
  EXPECT_EQ(t.edge_to, std::vector<int64_t>({1, 0, 2, 1}));
  ASSERT_EQ(t.edge_attr.size(), 4 * nrns::kEdgeFeatures);
  // 0 -> 1: no turn, 1 m along -z: the identity with translation (0, 0, -1).
  const std::vector<float> e01(t.edge_attr.begin(), t.edge_attr.begin() + 16);
  const std::vector<float> want01 = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -1, 0, 0, 0, 1};
  for (size_t i = 0; i < 16; ++i) EXPECT_NEAR(e01[i], want01[i], 1e-6f) << i;
  // 1 -> ghost: node 1 faces -z; the ghost stands 1 m to its left (-x) and
  // is turned +90 degrees about +Y: rotation [[0,0,1],[0,1,0],[-1,0,0]], translation (-1, 0, 0).
  const std::vector<float> e12(t.edge_attr.begin() + 32, t.edge_attr.begin() + 48);
  const std::vector<float> want12 = {0, 0, 1, -1, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1};
  for (size_t i = 0; i < 16; ++i) EXPECT_NEAR(e12[i], want12[i], 1e-6f) << i;
}

TEST(NrnsGraphTensors, MismatchedFeaturesAreNamedErrors) {
  nrns::TopoGraph g;
  g.addExplored(at(0, 0), {1, 2});
  g.addExplored(at(0, -1), {3});
  EXPECT_THROW(nrns::graphTensors(g), Error);
  EXPECT_EQ(nrns::graphTensors(nrns::TopoGraph()).nodes, 0u);
}
