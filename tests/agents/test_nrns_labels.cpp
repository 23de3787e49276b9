// NRNS's training labels worked out by hand.
#include "agents/nrns/train/NrnsLabels.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace navbench;
using V = Eigen::Vector3f;

namespace {

sim::Pose at(float x, float z, float yawDeg = 0.0f) {
  sim::Pose p;
  p.position = V(x, 0, z);
  p.yaw = sim::degToRad(yawDeg);
  return p;
}

}  // namespace

TEST(NrnsLabels, DistanceScoreSaturatesBeyondTheRootOfTen) {
  EXPECT_FLOAT_EQ(nrns::distanceScore(0.0), 1.0f);
  EXPECT_FLOAT_EQ(nrns::distanceScore(1.0), 0.9f);
  EXPECT_FLOAT_EQ(nrns::distanceScore(2.0), 0.6f);
  EXPECT_FLOAT_EQ(nrns::distanceScore(5.0), 0.0f);
  EXPECT_FLOAT_EQ(nrns::distanceScore(std::numeric_limits<double>::infinity()), 0.0f);
}

TEST(NrnsLabels, SwitchTiersAndTheGoalsBearing) {
  // The goal 0.8 m straight ahead (yaw 0 looks along -z), facing 50 degrees
  // away, walkable in a straight line: tier 1 (60 deg, 1 m, 1.1).
  nrns::PairLabel l = nrns::pairLabel(at(0, 0), at(0, -0.8f, 50), 0.8);
  EXPECT_TRUE(l.near);
  EXPECT_NEAR(l.rho, 0.8f, 1e-6f);
  EXPECT_NEAR(l.phi, 0.0f, 1e-6f);
  EXPECT_NEAR(l.closeness, 1.0f - 0.8f / 3.0f, 1e-6f);
  // 2 m ahead, 30 degrees: only tier 2 could hold; a 1.02 detour fails it.
  EXPECT_TRUE(nrns::pairLabel(at(0, 0), at(0, -2, 30), 2.0).near);
  EXPECT_FALSE(nrns::pairLabel(at(0, 0), at(0, -2, 30), 2.04).near);
  // 3 m ahead needs 25 degrees and a straight walk.
  EXPECT_TRUE(nrns::pairLabel(at(0, 0), at(0, -3, 20), 3.0).near);
  EXPECT_FALSE(nrns::pairLabel(at(0, 0), at(0, -3, 30), 3.0).near);
  EXPECT_FALSE(nrns::pairLabel(at(0, 0), at(0, -4, 0), 4.0).near);
  // The goal 1 m to the left (-x from yaw 0): bearing +90 degrees.
  l = nrns::pairLabel(at(0, 0), at(-1, 0), 1.0);
  EXPECT_NEAR(l.phi, sim::kPi / 2, 1e-5f);
  // Behind a wall: far by walking though near by eye.
  EXPECT_FALSE(nrns::pairLabel(at(0, 0), at(0, -0.5f), 3.0).near);
  EXPECT_FALSE(nrns::pairLabel(at(0, 0), at(0, -0.5f), std::numeric_limits<double>::infinity()).near);
  sim::Pose bad = at(0, 0);
  bad.yaw = NAN;
  EXPECT_THROW(nrns::pairLabel(bad, at(0, 1), 1.0), Error);
}

TEST(NrnsLabels, NodeStepsKeepTheLastPose) {
  EXPECT_EQ(nrns::nodeSteps(10, 4), std::vector<size_t>({0, 4, 8, 9}));
  EXPECT_EQ(nrns::nodeSteps(9, 4), std::vector<size_t>({0, 4, 8}));
  EXPECT_EQ(nrns::nodeSteps(1, 4), std::vector<size_t>({0}));
  EXPECT_TRUE(nrns::nodeSteps(0, 4).empty());
  EXPECT_THROW(nrns::nodeSteps(5, 0), Error);
}
