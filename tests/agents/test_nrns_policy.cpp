// NRNS's decision loop in closed loop, with networks that answer from the
// scene's true geometry: ghost scores from the geodesic to the goal, the
// switch when the goal is within 1.5 m, the goal head with its true distance
// and bearing. With answers this good the loop must walk from one room,
// through the door, to the goal in the other, and STOP within 1 m: this
// tests the graph, ghosts, open-loop moves (cut short by collisions) and the
// last mile, not learning.
#include "agents/nrns/NrnsPolicy.h"
#include "core/Error.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "sim/CollisionWorld.h"
#include "sim/Simulator.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace navbench;
using V = Eigen::Vector3f;
namespace fx = navbench::testing;

namespace {

/// "Networks" that read the truth: the feature is the place (x, z, yaw),
/// the goal's feature the goal's place.
class TrueNets : public nrns::NrnsNets {
 public:
  TrueNets(std::shared_ptr<const nav::Geodesic> geodesic, V goal, const sim::Simulator& sim)
      : geodesic_(std::move(geodesic)), goal_(goal), sim_(sim) {}
  std::vector<float> encode(const cv::Mat&) override {
    ++encodes;
    const sim::Pose p = sim_.pose();
    return {p.position.x(), p.position.z(), p.yaw};
  }
  float switchProbability(const std::vector<float>& c, const std::vector<float>&) override {
    return std::hypot(c[0] - goal_.x(), c[1] - goal_.z()) < 1.5f ? 1.0f : 0.0f;
  }
  std::pair<float, float> goalEstimate(const std::vector<float>& c, const std::vector<float>&) override {
    const V here(c[0], 0, c[1]);
    return {std::hypot(goal_.x() - c[0], goal_.z() - c[1]), sim::wrapAngle(sim::yawTowards(here, goal_) - c[2])};
  }
  std::vector<float> ghostScores(const nrns::TopoGraph& g, const std::vector<float>&) override {
    std::vector<float> s;
    for (const nrns::GhostNode& ghost : g.ghosts()) {
      const double d = geodesic_->distance(ghost.position, goal_);
      // Not NRNS's saturating label (flat beyond 3.2 m): an informative score
      // everywhere, so the walk tests the loop rather than the label's range.
      s.push_back(std::isfinite(d) ? static_cast<float>(1.0 - d / 20.0) : 0.0f);
    }
    return s;
  }
  int encodes = 0;

 private:
  std::shared_ptr<const nav::Geodesic> geodesic_;
  V goal_;
  const sim::Simulator& sim_;
};

}  // namespace

TEST(NrnsPolicy, WalksThroughTheDoorToTheGoalWithTrueAnswers) {
  auto scene = fx::share(fx::twoRoomsWithDoor(1.0f));
  auto world = std::make_shared<const sim::CollisionWorld>(*scene);
  auto geodesic = std::make_shared<const nav::Geodesic>(nav::NavigableSpace::build(*scene));
  sim::SimulatorConfig config;
  config.camera.width = 160;
  config.camera.height = 120;
  sim::Simulator sim(scene, world, config);
  const V goal(2.5f, 0, 1.5f);
  auto nets = std::make_shared<TrueNets>(geodesic, goal, sim);
  nrns::NrnsPolicy policy(nets);
  sim::Pose start;
  start.position = V(-2.5f, 0, -1.5f);
  start.yaw = 0.5f;
  const sim::Observation* o = &sim.reset(start);
  policy.reset(o->rgb);
  int steps = 0;
  for (; steps < 500; ++steps) {
    const sim::Action a = policy.act(o->rgb, o->depth, o->pose, o->collided);
    if (a == sim::Action::Stop) break;
    o = &sim.step(a);
  }
  const V end = sim.pose().position;
  EXPECT_LT(steps, 500);
  EXPECT_LE(std::hypot(end.x() - goal.x(), end.z() - goal.z()), 1.0f) << end.transpose() << " after " << steps;
  EXPECT_STREQ(policy.phase(), "done");
  EXPECT_GE(policy.graph().explored().size(), 4u);
  EXPECT_GT(nets->encodes, 4);
  // The graph's explored nodes trace the walk: consecutive ones linked.
  for (size_t i = 1; i < policy.graph().explored().size(); ++i) {
    const auto& links = policy.graph().explored()[i].links;
    EXPECT_NE(std::find(links.begin(), links.end(), i - 1), links.end()) << i;
  }
}

TEST(NrnsPolicy, NoNetworksIsANamedError) { EXPECT_THROW(nrns::NrnsPolicy(nullptr), Error); }
