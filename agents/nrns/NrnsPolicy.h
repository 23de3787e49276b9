#pragma once
// NRNS's decision loop (its navigate.py), one action per call, with the
// networks behind an interface so the loop is testable without weights.
// At each decision point the agent:
//  1. adds an explored node where it stands, with its view's feature;
//  2. asks the switch whether the goal is near (>= switch_threshold): if so,
//     the goal head's (rho, phi) gives a point, and the local planner walks
//     there (the last mile, at most last_mile_steps) and STOPs;
//  3. else adds the valid ghosts of its depth, scores every live ghost with
//     the distance network, and goes for the one of least cost
//     (TopoGraph::cost): backtracking with the planner to the ghost's parent
//     when that is not the current node (at most backtrack_steps), then
//     ceil(turn / 15 degrees) turns and round(1 m / 0.25 m) steps, open loop.
// It STOPs when no ghost is left. Poses come from the pose sensor (NRNS
// reads odometry; with pose noise on, the noisy one).
//
// Deviations from NRNS's code: the local map accumulates over the episode
// (NRNS builds a fresh one for each last mile); last-mile steps count
// towards the 500 (NRNS does not count them); no virtual views when few
// ghosts remain; a forward step that collides ends the open-loop move, and
// the next decision takes no ghost straight ahead (within 15 degrees): a
// wall closer than the depth camera's near plane leaves no depth to see.
#include "agents/nrns/Ghosts.h"
#include "agents/nrns/LocalNav.h"
#include "agents/nrns/TopoGraph.h"
#include "sim/Observation.h"

#include <deque>
#include <functional>
#include <memory>
#include <vector>

namespace navbench::nrns {

/// What the loop asks the networks. Features are the encoder's.
class NrnsNets {
 public:
  virtual ~NrnsNets() = default;
  virtual std::vector<float> encode(const cv::Mat& rgb) = 0;
  /// Probability that the goal is near enough to go for it.
  virtual float switchProbability(const std::vector<float>& current, const std::vector<float>& goal) = 0;
  /// The goal's distance (m) and bearing (radians, left positive) from the
  /// current view.
  virtual std::pair<float, float> goalEstimate(const std::vector<float>& current, const std::vector<float>& goal) = 0;
  /// The distance network's score (1 - min(d^2, 10) / 10) for every ghost of
  /// `graph` (dead ones included: their scores are ignored).
  virtual std::vector<float> ghostScores(const TopoGraph& graph, const std::vector<float>& goal) = 0;
};

struct NrnsPolicyConfig {
  float switch_threshold = 0.55f;
  int last_mile_steps = 100;
  int backtrack_steps = 50;
  float forward_step_m = kProtocol.forward_step_m;
  float turn_deg = kProtocol.turn_deg;
  EgoMapConfig ego;       ///< ghost validity's map (the wall band)
  GhostConfig ghosts;
  LocalMapConfig local;   ///< backtracking and the last mile (25-150 cm)
  PlannerConfig planner;
  TopoGraphConfig graph;
};

class NrnsPolicy {
 public:
  NrnsPolicy(std::shared_ptr<NrnsNets> nets, NrnsPolicyConfig config = {});
  /// A new episode with the goal's RGB image.
  void reset(const cv::Mat& goal_rgb);
  /// The next action for this observation, seen from `pose` (the sensor's);
  /// `collided`: the last forward step hit something.
  sim::Action act(const cv::Mat& rgb, const cv::Mat& depth, const sim::Pose& pose, bool collided = false);

  /// An extra test every valid ghost of the current decision must pass
  /// (null: none): nrns+navmesh's ground-truth check.
  using GhostCheck = std::function<bool(const Ghost& ghost)>;
  void setGhostCheck(GhostCheck check) { ghost_check_ = std::move(check); }

  const TopoGraph& graph() const { return graph_; }
  /// What the loop is doing: "decide", "move", "backtrack", "last mile", "done".
  const char* phase() const;

 private:
  enum class Phase { Decide, Move, Backtrack, LastMile, Done };
  sim::Action decide(const cv::Mat& rgb, const cv::Mat& depth, const sim::Pose& pose, bool blocked);
  /// Queues the turns and steps from `pose` to ghost `g`.
  void queueMoveTo(size_t g, const sim::Pose& pose);

  std::shared_ptr<NrnsNets> nets_;
  NrnsPolicyConfig config_;
  GhostCheck ghost_check_;
  TopoGraph graph_;
  LocalMap local_;
  std::vector<float> goal_;
  std::deque<sim::Action> queue_;
  Phase phase_ = Phase::Decide;
  size_t current_ = 0;      ///< the explored node the agent last stood at
  size_t target_ghost_ = 0;
  Eigen::Vector3f target_ = Eigen::Vector3f::Zero();  ///< backtrack node or last-mile point
  int phase_steps_ = 0;
  int nesting_ = 0;    ///< act() calls in progress (decide re-enters it)
  int decisions_ = 0;  ///< decisions taken for the current action
};

}  // namespace navbench::nrns
