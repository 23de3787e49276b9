#pragma once
// The agent interface of the NRNS image-goal setting: an agent is reset with
// the goal observation (RGB-D rendered at the goal pose), then asked for one
// action per observation (RGB, depth, collided flag). Agents never see pose,
// GPS or compass. A privileged agent (the oracle) says so via privileged() and
// then receives a PrivilegedInfo through which it may ask geodesic questions.
#include "sim/Observation.h"
#include "sim/Pose.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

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
};

/// Everything an agent learns at the start of an episode.
struct EpisodeStart {
  GoalObservation goal;
  /// Seed for agents with randomness, derived from the episode id (so results
  /// do not depend on the order or thread episodes run in).
  uint64_t seed = 0;
  /// Non-null only for agents whose privileged() is true; valid until the
  /// episode ends.
  PrivilegedInfo* privileged = nullptr;
};

/// A navigation policy. One instance runs one episode at a time on one
/// thread; the evaluator creates one instance per worker thread.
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

}  // namespace navbench::agents
