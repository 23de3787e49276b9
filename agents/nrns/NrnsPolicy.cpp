#include "agents/nrns/NrnsPolicy.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::nrns {

NrnsPolicy::NrnsPolicy(std::shared_ptr<NrnsNets> nets, NrnsPolicyConfig config)
    : nets_(std::move(nets)), config_(std::move(config)), graph_(config_.graph), local_(config_.local) {
  if (!nets_) fail("NRNS policy: no networks");
}

void NrnsPolicy::reset(const cv::Mat& goal_rgb) {
  graph_.reset();
  local_.reset();
  queue_.clear();
  goal_ = nets_->encode(goal_rgb);
  phase_ = Phase::Decide;
  phase_steps_ = 0;
}

const char* NrnsPolicy::phase() const {
  switch (phase_) {
    case Phase::Decide: return "decide";
    case Phase::Move: return "move";
    case Phase::Backtrack: return "backtrack";
    case Phase::LastMile: return "last mile";
    case Phase::Done: return "done";
  }
  return "?";
}

void NrnsPolicy::queueMoveTo(size_t g, const sim::Pose& pose) {
  const GhostNode& ghost = graph_.ghosts().at(g);
  const Eigen::Vector3f d = ghost.position - pose.position;
  const float turn = sim::wrapAngle(sim::yawTowards(pose.position, ghost.position) - pose.yaw);
  const int turns = static_cast<int>(std::ceil(std::abs(sim::radToDeg(turn)) / config_.turn_deg - 1e-3f));
  for (int i = 0; i < turns; ++i) queue_.push_back(turn > 0 ? sim::Action::TurnLeft : sim::Action::TurnRight);
  const int steps = static_cast<int>(std::lround(std::hypot(d.x(), d.z()) / config_.forward_step_m));
  for (int i = 0; i < steps; ++i) queue_.push_back(sim::Action::MoveForward);
  graph_.dropGhost(g);  // walked to: the node made there replaces it
}

sim::Action NrnsPolicy::act(const cv::Mat& rgb, const cv::Mat& depth, const sim::Pose& pose, bool collided) {
  struct Nest {
    int& n;
    ~Nest() { --n; }
  } nest{++nesting_};
  if (nesting_ == 1) decisions_ = 0;
  local_.add(depth, pose);
  if (collided && phase_ == Phase::Move) {
    queue_.clear();  // walked into something: decide again from here
    phase_ = Phase::Decide;
  }
  switch (phase_) {
    case Phase::Done:
      return sim::Action::Stop;
    case Phase::LastMile: {
      const sim::Action a = planStep(local_, pose, target_, config_.planner);
      if (a == sim::Action::Stop || ++phase_steps_ > config_.last_mile_steps) {
        phase_ = Phase::Done;
        return sim::Action::Stop;
      }
      return a;
    }
    case Phase::Backtrack: {
      const sim::Action a = planStep(local_, pose, target_, config_.planner);
      if (a != sim::Action::Stop && ++phase_steps_ <= config_.backtrack_steps) return a;
      // Arrived at the ghost's parent (or gave up): go for the ghost from here.
      if (graph_.ghosts().at(target_ghost_).alive) queueMoveTo(target_ghost_, pose);
      phase_ = Phase::Move;
      [[fallthrough]];
    }
    case Phase::Move:
      if (!queue_.empty()) {
        const sim::Action a = queue_.front();
        queue_.pop_front();
        return a;
      }
      phase_ = Phase::Decide;
      [[fallthrough]];
    case Phase::Decide:
      return decide(rgb, depth, pose, collided);
  }
  return sim::Action::Stop;
}

sim::Action NrnsPolicy::decide(const cv::Mat& rgb, const cv::Mat& depth, const sim::Pose& pose, bool blocked) {
  // Decisions that lead nowhere from here (a backtrack target the map walls
  // off, a ghost where the agent stands) may chain; after a few, turn and
  // look again instead of deciding without moving.
  if (++decisions_ > 4) return sim::Action::TurnLeft;
  const std::vector<float> feature = nets_->encode(rgb);
  current_ = graph_.addExplored(pose, feature);
  if (nets_->switchProbability(feature, goal_) >= config_.switch_threshold) {
    const auto [rho, phi] = nets_->goalEstimate(feature, goal_);
    sim::Pose towards = pose;
    towards.yaw = sim::wrapAngle(pose.yaw + phi);
    target_ = pose.position + towards.forward() * rho;
    phase_ = Phase::LastMile;
    phase_steps_ = 0;
    return act(rgb, depth, pose, false);  // the map already holds this frame: adding it again changes nothing
  }
  const float ahead = sim::degToRad(15.0f) + 1e-4f;
  for (const Ghost& g : ghostsOf(egocentricMap(depth, config_.ego), config_.ego.cell_m, config_.ghosts))
    if (g.valid && !(blocked && std::abs(g.angle_rad) <= ahead) && (!ghost_check_ || ghost_check_(g)))
      graph_.addGhost(current_, g.angle_rad, g.distance_m);
  const size_t pick = graph_.best(current_, nets_->ghostScores(graph_, goal_));
  if (pick == graph_.ghosts().size()) {
    phase_ = Phase::Done;
    return sim::Action::Stop;
  }
  const size_t parent = graph_.ghosts()[pick].parent;
  if (parent != current_) {
    target_ghost_ = pick;
    target_ = graph_.explored()[parent].pose.position;
    phase_ = Phase::Backtrack;
    phase_steps_ = 0;
    return act(rgb, depth, pose, false);
  }
  queueMoveTo(pick, pose);
  phase_ = Phase::Move;
  if (queue_.empty()) return decide(rgb, depth, pose, blocked);  // a ghost where it stands: choose again
  const sim::Action a = queue_.front();
  queue_.pop_front();
  return a;
}

}  // namespace navbench::nrns
