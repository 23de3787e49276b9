#pragma once
// The action that follows the geodesic shortest path to a goal, as Habitat's
// ShortestPathFollower gives it: turn towards the next waypoint of the path
// when the heading error exceeds half a turn step, otherwise move forward;
// STOP on arrival. It drives episode generation (the goal pose is where it
// ends), the oracle baseline and expert demonstrations.
//
// The path is planned once and reused while the agent stays on it; it is
// replanned when the agent drifts off it, when a forward move was blocked or
// cut short by sliding, or when the goal changes. A forward move that makes
// no headway twice in a row starts a short escape (turn away, two steps,
// replan; each further escape turns one step more, to the same side),
// so a corner the body catches on never traps the follower.
//
// Not thread-safe (it caches the path): one follower per agent.
#include "nav/Geodesic.h"
#include "sim/Observation.h"
#include "sim/Pose.h"

#include <Eigen/Core>

#include <deque>
#include <vector>

namespace navbench::nav {

/// Why the follower answered what it answered last.
enum class FollowerStatus {
  Moving,       ///< on its way (forward or a turn)
  Arrived,      ///< STOP: within goal radius, or no action gets it closer
  Unreachable,  ///< STOP: no path from here to the goal (+inf geodesic)
};

/// "moving", "arrived", "unreachable".
const char* followerStatusName(FollowerStatus status);

class ShortestPathFollower {
 public:
  /// `geodesic` must outlive the follower. `forward_step` (meters) and
  /// `turn_deg` (degrees) must match the simulator's actions. STOP comes when
  /// the agent is within `goal_radius` meters (3-D) of the goal, or closer
  /// than half a forward step horizontally, where no forward move can bring it
  /// nearer (so a radius below half a step still terminates).
  explicit ShortestPathFollower(const Geodesic& geodesic, float forward_step = 0.25f,
                                float turn_deg = 15.0f, float goal_radius = 0.05f);

  /// The next action for an agent at `pose` heading for `goal` (feet
  /// positions, meters). Call once per simulator step with the pose the step
  /// produced; the follower notices blocked moves by comparing poses.
  sim::Action nextAction(const sim::Pose& pose, const Eigen::Vector3f& goal);

  /// Forgets the cached path and motion history (a new episode).
  void reset();

  FollowerStatus status() const { return status_; }
  /// The path currently followed (empty before the first call or when unreachable).
  const std::vector<Eigen::Vector3f>& path() const { return path_; }
  /// Geodesic plans made so far (each a Geodesic::path query).
  int plans() const { return plans_; }
  float goalRadius() const { return goal_radius_; }

 private:
  void plan(const Eigen::Vector3f& from);
  sim::Action remember(const sim::Pose& pose, sim::Action action);

  const Geodesic& geodesic_;
  float forward_step_;
  float turn_rad_;
  float goal_radius_;

  Eigen::Vector3f goal_ = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  std::vector<Eigen::Vector3f> path_;
  size_t next_ = 0;  // index into path_ of the waypoint being approached
  FollowerStatus status_ = FollowerStatus::Moving;
  int plans_ = 0;

  bool has_last_ = false;
  sim::Pose last_pose_;
  sim::Action last_action_ = sim::Action::Stop;
  int blocked_ = 0;                 // consecutive forward moves without headway
  int escapes_ = 0;                 // escapes since the last good progress
  int clean_forwards_ = 0;          // full-length forward moves in a row
  sim::Action escape_turn_ = sim::Action::TurnLeft;  // side escapes turn to
  std::deque<sim::Action> forced_;  // escape actions still to play
};

}  // namespace navbench::nav
