// NRNS's topological graph by hand: links in visiting order and by
// nearness, ghosts absorbed where the agent comes to stand, fewest-link
// paths, and the selection cost worked out for a known ghost.
#include "agents/nrns/TopoGraph.h"
#include "core/Error.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace navbench;
using V = Eigen::Vector3f;

namespace {

sim::Pose at(float x, float z, float yaw = 0.0f) { return navbench::testing::floorPose(x, z, yaw); }

}  // namespace

TEST(NrnsGraph, LinksFollowTheWalkAndCloseLoops) {
  nrns::TopoGraph g;
  g.addExplored(at(0, 0), {});
  g.addExplored(at(0, -1), {});
  g.addExplored(at(0, -2), {});
  EXPECT_EQ(g.explored()[0].links, std::vector<size_t>({1}));  // 1 m apart: not linked to node 2
  EXPECT_EQ(g.path(0, 2), std::vector<size_t>({0, 1, 2}));
  // Back near the start, facing the same way: linked to node 0 (0.22 m) and
  // node 1 (0.81 m) as well as to node 2, the previous one.
  const size_t back = g.addExplored(at(0.1f, -0.2f, 0.1f), {});
  EXPECT_EQ(g.explored()[back].links.size(), 3u);
  EXPECT_EQ(g.path(back, 0), std::vector<size_t>({back, 0}));
  // Facing the other way it is a different place: only the walk's link.
  const size_t turned = g.addExplored(at(0.0f, -2.1f, sim::kPi), {});
  EXPECT_EQ(g.explored()[turned].links, std::vector<size_t>({back}));
  EXPECT_TRUE(nrns::TopoGraph().path(0, 1).empty());
}

TEST(NrnsGraph, GhostsSitOneMetreOutAndAreAbsorbedWhereTheAgentStands) {
  nrns::TopoGraph g;
  g.addExplored(at(0, 0), {});
  const size_t ahead = g.addGhost(0, 0.0f, 1.0f);
  const size_t left = g.addGhost(0, sim::degToRad(90), 1.0f);
  EXPECT_NEAR(g.ghosts()[ahead].position.z(), -1.0f, 1e-6f);   // yaw 0 looks along -z
  EXPECT_NEAR(g.ghosts()[left].position.x(), -1.0f, 1e-6f);    // left of -z is -x
  g.addExplored(at(0.05f, -1.1f, 0.2f), {});                    // 0.11 m and 11 degrees off
  EXPECT_FALSE(g.ghosts()[ahead].alive);
  EXPECT_TRUE(g.ghosts()[left].alive);
  EXPECT_THROW(g.addGhost(7, 0.0f, 1.0f), Error);
}

TEST(NrnsGraph, TheCostIsNrnsWeightedSum) {
  nrns::TopoGraph g;
  g.addExplored(at(0, 0), {});
  g.addExplored(at(0, -1), {});
  g.addExplored(at(0, -2), {});
  const size_t side = g.addGhost(0, sim::degToRad(90), 1.0f);
  const size_t ahead = g.addGhost(2, 0.0f, 1.0f);
  // From node 2: two links back to node 0, a 90-degree turn there, score 0.8:
  // 10 * 0.2 + 0.25 * 2 + 0.25 * 90 / 15 = 2 + 0.5 + 1.5.
  EXPECT_NEAR(g.cost(2, side, 0.8f), 4.0f, 1e-5f);
  // Straight on from where it stands, score 0.5: 10 * 0.5 = 5.
  EXPECT_NEAR(g.cost(2, ahead, 0.5f), 5.0f, 1e-5f);
  EXPECT_EQ(g.best(2, {0.8f, 0.5f}), side);
  EXPECT_EQ(g.best(2, {0.8f, 0.95f}), ahead);  // 0.5 < 4
  g.dropGhost(side);
  g.dropGhost(ahead);
  EXPECT_EQ(g.best(2, {0.8f, 0.5f}), g.ghosts().size());  // none left
  EXPECT_THROW(g.best(2, {0.8f}), Error);
}
