#include "eval/EpisodeProtocol.h"

#include "core/Error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace navbench::eval {

namespace {
metrics::Point3 point(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }
metrics::Point3 point(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }
}  // namespace

std::string startProblem(const episodes::Episode& ep, const nav::NavigableSpace& space, const std::string& scene) {
  const sim::Pose start = ep.start.toPose(), goal = ep.goal.toPose();
  if (!start.isFinite() || !goal.isFinite()) return "start or goal pose is not finite";
  if (!space.snap(start.position, 0.1f))
    return fmt::format("start_position [{:.3f}, {:.3f}, {:.3f}] is not navigable in '{}'", start.position.x(),
                       start.position.y(), start.position.z(), scene);
  return "";
}

sim::Observation EpisodeProtocol::start(sim::Simulator& sim, const episodes::Episode& ep, int max_steps) {
  NAVBENCH_ASSERT(max_steps >= 1);
  sim_ = &sim;
  max_steps_ = max_steps;
  sim::Observation goal = sim.renderAt(ep.goal.toPose());
  obs_ = &sim.reset(ep.start.toPose());
  end_ = metrics::EpisodeEnd();
  end_.goal_position = point(ep.goal.position);
  end_.length_shortest = ep.length_shortest;
  steps_ = collisions_ = 0;
  path_ = 0.0;
  over_ = truncated_ = false;
  goal_yaw_ = ep.goal.toPose().yaw;
  min_distance_ = std::numeric_limits<double>::infinity();
  first_within_ = -1;
  goal_in_view_ = false;
  observePose();
  return goal;
}

bool EpisodeProtocol::step(sim::Action action, const std::string* agent_error) {
  NAVBENCH_ASSERT(running());
  ++steps_;
  if (agent_error) {
    end_.agent_error = true;
    end_.agent_error_message = *agent_error;
    over_ = true;
  } else if (action == sim::Action::Stop) {
    end_.stop_called = true;
    over_ = true;
  } else {
    obs_ = &sim_->step(action);
    path_ += obs_->moved;
    collisions_ += obs_->collided ? 1 : 0;
    observePose();
    over_ = truncated_ = steps_ >= max_steps_;
  }
  return over_;
}

void EpisodeProtocol::failAtStart(std::string message) {
  NAVBENCH_ASSERT(running() && steps_ == 0);
  end_.agent_error = true;
  end_.agent_error_message = std::move(message);
  over_ = true;
}

void EpisodeProtocol::observePose() {
  const double d = distanceToGoal();
  min_distance_ = std::min(min_distance_, d);
  if (!metrics::isSuccess(true, d)) return;  // the success rule, radius included
  if (first_within_ < 0) first_within_ = steps_;
  const double off = std::remainder(static_cast<double>(sim_->pose().yaw) - goal_yaw_, 2.0 * M_PI);
  goal_in_view_ |= std::abs(off) <= metrics::kGoalViewDeg * M_PI / 180.0;
}

double EpisodeProtocol::distanceToGoal() const {
  NAVBENCH_ASSERT(sim_);
  return metrics::euclideanDistance(point(sim_->pose().position), end_.goal_position);
}

metrics::EpisodeScore EpisodeProtocol::score() {
  NAVBENCH_ASSERT(sim_);
  over_ = true;
  end_.final_position = point(sim_->pose().position);
  end_.path_length = path_;
  return metrics::scoreEpisode(end_);
}

}  // namespace navbench::eval
