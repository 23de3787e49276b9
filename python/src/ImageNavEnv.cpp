#include "ImageNavEnv.h"

#include "core/Error.h"
#include "episodes/Dataset.h"

namespace navbench::python {

ImageNavEnv::ImageNavEnv(const std::string& episodes_dir, const std::string& scenes_dir, ImageNavEnvConfig config)
    : config_(config), cache_(config.up, sim::AgentShape{}) {
  if (config_.width < 1 || config_.height < 1)
    fail("ImageNavEnv: size {}x{} must be positive", config_.width, config_.height);
  if (config_.max_steps < 1) fail("ImageNavEnv: max_steps {} must be >= 1", config_.max_steps);
  episodes_ = episodes::readDataset(episodes_dir);
  if (episodes_.empty()) fail("ImageNavEnv: '{}' holds no episodes", episodes_dir);
  for (const episodes::Episode& e : episodes_) scene_paths_.push_back(episodes::resolveScenePath(e, scenes_dir, episodes_dir));
}

const episodes::Episode& ImageNavEnv::episode() const {
  if (!started_) fail("ImageNavEnv: no episode yet (call reset)");
  return episodes_[index_];
}

const sim::Pose& ImageNavEnv::pose() const {
  if (!sim_) fail("ImageNavEnv: no episode yet (call reset)");
  return sim_->pose();
}

const sim::Observation& ImageNavEnv::reset(std::optional<size_t> index) {
  const size_t i = index.value_or(next_);
  if (i >= episodes_.size()) fail("ImageNavEnv: episode index {} is out of range (0..{})", i, episodes_.size() - 1);
  started_ = false;  // until this one starts
  const episodes::Episode& ep = episodes_[i];
  if (!resources_ || resources_->path != scene_paths_[i]) {
    sim_.reset();  // one EGL context at a time
    follower_.reset();
    resources_ = cache_.get(scene_paths_[i]);
    sim::SimulatorConfig sc;
    sc.camera.width = config_.width;
    sc.camera.height = config_.height;
    sim_ = std::make_unique<sim::Simulator>(resources_->scene, resources_->collision, sc);
    follower_ = std::make_unique<nav::ShortestPathFollower>(*resources_->geodesic, sc.forward_step, sc.turn_deg);
  }
  if (const std::string why = eval::startProblem(ep, *resources_->space, scene_paths_[i]); !why.empty())
    fail("ImageNavEnv: episode {} ({}): {}", ep.episode_id, ep.split().name(), why);
  goal_ = run_.start(*sim_, ep, config_.max_steps);
  follower_->reset();
  index_ = i;
  next_ = (i + 1) % episodes_.size();
  started_ = true;
  outcome_.reset();
  return run_.observation();
}

const sim::Observation& ImageNavEnv::step(sim::Action action) {
  if (!running())
    fail("ImageNavEnv: step() with no episode running ({})", started_ ? "it ended: call reset" : "call reset first");
  if (run_.step(action)) {
    const metrics::EpisodeScore s = run_.score();
    outcome_ = EpisodeOutcome{s.success, s.spl, s.final_distance_to_goal, std::string(metrics::terminationName(s.termination))};
  }
  return run_.observation();
}

double ImageNavEnv::distanceToGoal() const {
  episode();  // names the problem before any episode
  return run_.distanceToGoal();
}

double ImageNavEnv::geodesicToGoal() const {
  return resources_->geodesic->distance(pose().position, episode().goal.toPose().position);
}

sim::Action ImageNavEnv::shortestPathAction() {
  if (!running()) fail("ImageNavEnv: shortest_path_action() with no episode running");
  return follower_->nextAction(sim_->pose(), episode().goal.toPose().position);
}

}  // namespace navbench::python
