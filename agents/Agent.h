#pragma once
// The agent interface of the NRNS image-goal setting: an agent is reset with
// the goal observation (RGB-D rendered at the goal pose), then asked for one
// action per observation (RGB, depth, collided flag). Agents never see pose,
// GPS or compass. A privileged agent (the oracle) says so via privileged() and
// then receives a PrivilegedInfo through which it may ask geodesic questions.
//
// Model and state (as MuJoCo's mjModel/mjData): an AgentModel is the const
// part (weights, configuration), loaded once per process and shared by every
// worker thread; an Agent is one episode's mutable state, made by the model
// and cheap to make again (after an agent error the evaluator makes a fresh
// one; the model is never reloaded). The evaluator runs B episodes per worker
// in lockstep and asks the model for all B actions at once (actBatch), so a
// learned model can run one batched forward pass.
#include "core/FrameMemo.h"
#include "core/Protocol.h"
#include "sim/Observation.h"
#include "sim/Pose.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace navbench::agents {

/// Which camera sensors an agent reads. The evaluator renders only these, so
/// agents that ignore images (random, oracle) run at collision speed.
struct Sensors {
  bool rgb = true;
  bool depth = true;
  bool any() const { return rgb || depth; }
};

/// What an agent sees at each step. The Mats are views of the simulator's
/// buffers (no copy); they are valid only during the act() call.
struct StepObservation {
  cv::Mat rgb;            ///< height x width, CV_8UC3, RGB order
  cv::Mat depth;          ///< height x width, CV_32FC1, meters; 0 = no geometry
  bool collided = false;  ///< the previous MOVE_FORWARD hit something
  /// Work on this frame to share with the agents a wrapper passes it to
  /// (FrameMemo.h); null: nothing shared.
  std::shared_ptr<FrameMemo> memo;
};

/// The goal of an episode as the agent may see it: what the camera sees when
/// standing at the goal pose.
struct GoalObservation {
  cv::Mat rgb;    ///< CV_8UC3, RGB order
  cv::Mat depth;  ///< CV_32FC1, meters
};

/// Ground-truth questions a privileged agent may ask about the current
/// episode. Implemented by the evaluator on top of the episode's geodesic;
/// answers always refer to the agent's current (true) pose.
class PrivilegedInfo {
 public:
  virtual ~PrivilegedInfo() = default;
  /// Shortest walking distance (meters) from the agent to the goal; +inf
  /// when the goal is unreachable.
  virtual double geodesicToGoal() = 0;
  /// 3-D Euclidean distance (meters) from the agent's feet to the goal
  /// position, computed exactly as the success criterion computes it (double
  /// precision, the goal as stored in the episode file).
  virtual double euclideanToGoal() = 0;
  /// Next action of a shortest-path follower towards the goal; STOP once the
  /// follower has arrived or no path exists.
  virtual sim::Action shortestPathAction() = 0;
  /// The agent's true pose (meters, radians).
  virtual sim::Pose pose() = 0;
  /// The geodesic path from the agent's feet to the goal (meters; empty
  /// when the goal is unreachable).
  virtual std::vector<Eigen::Vector3f> shortestPathToGoal() = 0;
  /// Shortest walking distance (meters) between two points of the episode's
  /// home; +inf when either lies off the navigable floor or nothing joins
  /// them (NRNS's navmesh check of a ghost: nrns+navmesh).
  virtual double geodesicBetween(const Eigen::Vector3f& from, const Eigen::Vector3f& to) = 0;
};

/// The agent's true pose, for agents whose AgentInfo says uses_pose (as
/// NRNS's metric-map baseline reads it): a sensor like Habitat's
/// GPS+compass. Such agents are fair entries but marked in tables.
class PoseSensor {
 public:
  virtual ~PoseSensor() = default;
  /// The pose the agent stands at now (meters, radians).
  virtual sim::Pose pose() const = 0;
};

/// Everything an agent learns at the start of an episode.
struct EpisodeStart {
  GoalObservation goal;
  /// The camera, actions and success radius this episode runs under (the
  /// evaluator's simulator settings): agents take their geometry from here.
  Protocol protocol;
  /// Seed for agents with randomness, derived from the episode id (so results
  /// do not depend on the order or thread episodes run in).
  uint64_t seed = 0;
  /// Non-null only for agents whose privileged() is true; valid until the
  /// episode ends.
  PrivilegedInfo* privileged = nullptr;
  /// Non-null only for agents whose AgentInfo says uses_pose; valid until
  /// the episode ends.
  const PoseSensor* pose = nullptr;
};

/// One episode's state of a policy. One instance runs one episode at a time
/// on one thread; the evaluator keeps one per episode slot.
class Agent {
 public:
  virtual ~Agent() = default;
  /// Starts an episode.
  virtual void reset(const EpisodeStart& start) = 0;
  /// The next action given the current observation. May throw: the evaluator
  /// then records the episode as an agent error and goes on.
  virtual sim::Action act(const StepObservation& obs) = 0;
  /// True for agents that use ground truth (PrivilegedInfo); such agents are
  /// upper bounds, not fair entries.
  virtual bool privileged() const { return false; }
};

/// The const, shared part of a policy. Every const method may be called from
/// many worker threads at once.
class AgentModel {
 public:
  virtual ~AgentModel() = default;
  /// A fresh per-episode state using this model (no loading: cheap).
  virtual std::unique_ptr<Agent> newAgent() const = 0;
  /// One action per agent: actions[i] for agents[i] (made by this model's
  /// newAgent()) seeing observations[i]; the three vectors have one size.
  /// An agent that fails gets a non-empty errors[i] (its action is then
  /// ignored). The default asks each agent's act() in turn; a learned model
  /// overrides it to batch. A throw fails every agent of the batch.
  virtual void actBatch(const std::vector<Agent*>& agents, const std::vector<StepObservation>& observations,
                        std::vector<sim::Action>& actions, std::vector<std::string>& errors) const;
};

}  // namespace navbench::agents
