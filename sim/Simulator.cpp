#include "sim/Simulator.h"

#include "core/Error.h"

namespace navbench::sim {

Simulator::Simulator(std::shared_ptr<const Scene> scene,
                     std::shared_ptr<const CollisionWorld> collision, SimulatorConfig config)
    : scene_(std::move(scene)), collision_(std::move(collision)), config_(config) {
  NAVBENCH_ASSERT(scene_ && collision_);
  if (config_.render && (config_.rgb || config_.depth)) renderer_ = std::make_unique<Renderer>(*scene_, config_.camera);
}

Simulator::~Simulator() = default;

const Observation& Simulator::reset(const Pose& pose) {
  pose.requireFinite("Simulator::reset");
  obs_.pose = pose;
  obs_.pose.yaw = wrapAngle(pose.yaw);
  obs_.collided = false;
  obs_.moved = 0.0f;
  renderInto(obs_.pose, obs_);
  return obs_;
}

const Observation& Simulator::step(Action action) {
  obs_.collided = false;
  obs_.moved = 0.0f;
  switch (action) {
    case Action::MoveForward: {
      const MoveResult r =
          collision_->move(obs_.pose.position, obs_.pose.forward() * config_.forward_step);
      obs_.moved = (r.position - obs_.pose.position).norm();
      obs_.pose.position = r.position;
      obs_.collided = r.collided;
      break;
    }
    case Action::TurnLeft:
      obs_.pose.yaw = wrapAngle(obs_.pose.yaw + degToRad(config_.turn_deg));
      break;
    case Action::TurnRight:
      obs_.pose.yaw = wrapAngle(obs_.pose.yaw - degToRad(config_.turn_deg));
      break;
    case Action::Stop:
      return obs_;
  }
  renderInto(obs_.pose, obs_);
  return obs_;
}

Observation Simulator::renderAt(const Pose& pose) {
  pose.requireFinite("Simulator::renderAt");
  Observation obs;
  obs.pose = pose;
  renderInto(pose, obs);
  return obs;
}

void Simulator::renderInto(const Pose& pose, Observation& obs) {
  if (!renderer_) return;
  const Eigen::Vector3f eye = pose.position + Eigen::Vector3f(0.0f, config_.camera_height, 0.0f);
  renderer_->render(eye, pose.yaw, config_.rgb ? &obs.rgb : nullptr,
                    config_.depth ? &obs.depth : nullptr);
}

const Pose& Simulator::pose() const { return obs_.pose; }
const SimulatorConfig& Simulator::config() const { return config_; }
const Scene& Simulator::scene() const { return *scene_; }
const CollisionWorld& Simulator::collision() const { return *collision_; }
Renderer* Simulator::renderer() { return renderer_.get(); }

}  // namespace navbench::sim
