#include "nav/ShortestPathFollower.h"

#include <algorithm>
#include <cmath>

namespace navbench::nav {

namespace {

float horizontal(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

/// Horizontal distance from p to the segment [a, b].
float distanceToSegment(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector2f pa(p.x() - a.x(), p.z() - a.z());
  const Eigen::Vector2f ab(b.x() - a.x(), b.z() - a.z());
  const float len2 = ab.squaredNorm();
  const float t = len2 > 1e-12f ? std::clamp(pa.dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
  return (pa - t * ab).norm();
}

// Replan when the agent is farther than this from the leg it follows (meters).
constexpr float kMaxDeviation = 0.3f;
// A forward move shorter than this fraction of a step made no headway.
constexpr float kNoHeadway = 0.2f;
// A forward move shorter than this fraction of a step slid: replan.
constexpr float kShortMove = 0.9f;
// Longest escape turn, in turn steps.
constexpr int kMaxEscapeTurns = 6;
// Full forward steps in a row after which escapes start small again.
constexpr int kCleanForwards = 4;

}  // namespace

const char* followerStatusName(FollowerStatus status) {
  switch (status) {
    case FollowerStatus::Moving: return "moving";
    case FollowerStatus::Arrived: return "arrived";
    case FollowerStatus::Unreachable: return "unreachable";
  }
  return "unknown";
}

ShortestPathFollower::ShortestPathFollower(const Geodesic& geodesic, float forward_step,
                                           float turn_deg, float goal_radius)
    : geodesic_(geodesic),
      forward_step_(forward_step),
      turn_rad_(sim::degToRad(turn_deg)),
      goal_radius_(goal_radius) {}

void ShortestPathFollower::reset() {
  goal_ = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  path_.clear();
  next_ = 0;
  status_ = FollowerStatus::Moving;
  has_last_ = false;
  blocked_ = 0;
  escapes_ = 0;
  clean_forwards_ = 0;
  escape_turn_ = sim::Action::TurnLeft;
  forced_.clear();
}

void ShortestPathFollower::plan(const Eigen::Vector3f& from) {
  ++plans_;
  GeodesicPath p = geodesic_.path(from, goal_);
  path_ = p.reachable() ? std::move(p.points) : std::vector<Eigen::Vector3f>{};
  // points[0] is where the agent stands.
  next_ = path_.size() > 1 ? 1 : 0;
}

sim::Action ShortestPathFollower::remember(const sim::Pose& pose, sim::Action action) {
  has_last_ = true;
  last_pose_ = pose;
  last_action_ = action;
  return action;
}

sim::Action ShortestPathFollower::nextAction(const sim::Pose& pose, const Eigen::Vector3f& goal) {
  if (!(goal == goal_)) {  // also true while goal_ is NaN
    reset();
    goal_ = goal;
  }

  // What did the last forward move achieve?
  bool replan = path_.empty();
  if (has_last_ && last_action_ == sim::Action::MoveForward) {
    const float moved = horizontal(pose.position, last_pose_.position);
    if (moved < kShortMove * forward_step_) replan = true;  // slid or stopped: path is stale
    blocked_ = moved < kNoHeadway * forward_step_ ? blocked_ + 1 : 0;
    // A run of clean steps ends the trouble: the next escape starts small.
    clean_forwards_ = moved >= kShortMove * forward_step_ ? clean_forwards_ + 1 : 0;
    if (clean_forwards_ >= kCleanForwards) escapes_ = 0;
  }

  status_ = FollowerStatus::Moving;
  if ((pose.position - goal_).norm() <= goal_radius_) {
    status_ = FollowerStatus::Arrived;
    return remember(pose, sim::Action::Stop);
  }

  if (!forced_.empty()) {
    const sim::Action a = forced_.front();
    forced_.pop_front();
    if (forced_.empty()) path_.clear();  // plan afresh once the escape is done
    return remember(pose, a);
  }

  if (blocked_ >= 2) {
    // The same spot blocked us twice: turn away (further each time, always to
    // the same side so escapes add up), take two steps, then plan again from
    // wherever we got to.
    blocked_ = 0;
    ++escapes_;
    if (escapes_ == 1 && !path_.empty()) {
      const float error = sim::wrapAngle(sim::yawTowards(pose.position, path_[next_]) - pose.yaw);
      escape_turn_ = error < 0.0f ? sim::Action::TurnRight : sim::Action::TurnLeft;
    }
    const int turns = std::min(escapes_, kMaxEscapeTurns);
    for (int i = 1; i < turns; ++i) forced_.push_back(escape_turn_);
    forced_.push_back(sim::Action::MoveForward);
    forced_.push_back(sim::Action::MoveForward);
    return remember(pose, escape_turn_);
  }

  if (replan) plan(pose.position);
  if (path_.empty()) {
    status_ = FollowerStatus::Unreachable;
    return remember(pose, sim::Action::Stop);
  }

  // A waypoint counts as passed when it is within half a step (no forward
  // move gets nearer), or within a step with the agent already beyond it
  // along the next leg (stepping past a corner by less than half a step
  // would otherwise make the agent turn back for it, and thrash).
  auto passed = [&](size_t i) {
    const float d = horizontal(pose.position, path_[i]);
    if (d < 0.5f * forward_step_) return true;
    if (d >= forward_step_) return false;
    const Eigen::Vector3f out = path_[i + 1] - path_[i];
    const Eigen::Vector3f rel = pose.position - path_[i];
    return rel.x() * out.x() + rel.z() * out.z() > 0.0f;
  };
  auto advance = [&]() {
    while (next_ + 1 < path_.size() && passed(next_)) ++next_;
  };
  advance();
  if (next_ > 0 && distanceToSegment(pose.position, path_[next_ - 1], path_[next_]) > kMaxDeviation) {
    plan(pose.position);
    if (path_.empty()) {
      status_ = FollowerStatus::Unreachable;
      return remember(pose, sim::Action::Stop);
    }
    advance();
  }

  const Eigen::Vector3f& target = path_[next_];
  const bool final_leg = next_ + 1 == path_.size();
  if (final_leg && horizontal(pose.position, target) < 0.5f * forward_step_) {
    status_ = FollowerStatus::Arrived;
    return remember(pose, sim::Action::Stop);
  }

  const float error = sim::wrapAngle(sim::yawTowards(pose.position, target) - pose.yaw);
  if (std::fabs(error) > 0.5f * turn_rad_ + 1e-5f) {
    return remember(pose, error > 0.0f ? sim::Action::TurnLeft : sim::Action::TurnRight);
  }
  return remember(pose, sim::Action::MoveForward);
}

}  // namespace navbench::nav
