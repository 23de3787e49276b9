#include "sim/Simulator.h"

#include "core/Error.h"

namespace navbench::sim {

Simulator::Simulator(std::shared_ptr<const Scene> scene,
                     std::shared_ptr<const CollisionWorld> collision, SimulatorConfig config)
    : Simulator(std::move(scene), std::move(collision), config, nullptr) {}

Simulator::Simulator(std::shared_ptr<const Scene> scene, std::shared_ptr<const CollisionWorld> collision,
                     SimulatorConfig config, std::shared_ptr<Renderer> renderer)
    : scene_(std::move(scene)), collision_(std::move(collision)), config_(config) {
  NAVBENCH_ASSERT(scene_ && collision_);
  if (!config_.render || !(config_.rgb || config_.depth)) return;
  if (renderer) {
    const CameraSpec& a = renderer->camera();
    const CameraSpec& b = config_.camera;
    if (a.width != b.width || a.height != b.height || a.hfov_deg != b.hfov_deg || a.near_m != b.near_m ||
        a.far_m != b.far_m || a.cull_back_faces != b.cull_back_faces || a.mipmaps != b.mipmaps)
      fail("Simulator: a shared renderer's camera ({}x{}, {} deg) is not this simulator's ({}x{}, {} deg)", a.width,
           a.height, a.hfov_deg, b.width, b.height, b.hfov_deg);
    renderer_ = std::move(renderer);
  } else {
    renderer_ = std::make_shared<Renderer>(*scene_, config_.camera);
  }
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

void Simulator::seedNoise(uint64_t seed) { noise_ = SeededRng(seed); }

const Observation& Simulator::step(Action action) {
  obs_.collided = false;
  obs_.moved = 0.0f;
  const ActuationNoise& n = config_.actuation;
  // Noise terms are drawn in a fixed order, and only where their spread is
  // set: without noise the motion is the ideal agent's, bit for bit.
  const auto draw = [&](float mean, float std) { return truncatedGaussian(noise_, mean, std); };
  const auto moveBy = [&](const Eigen::Vector3f& displacement) {
    const MoveResult r = collision_->move(obs_.pose.position, displacement, config_.sliding);
    obs_.moved = (r.position - obs_.pose.position).norm();
    obs_.pose.position = r.position;
    obs_.collided = r.collided;
  };
  const Eigen::Vector3f f = obs_.pose.forward();
  const Eigen::Vector3f right(-f.z(), 0.0f, f.x());  // the agent's right, on the floor
  switch (action) {
    case Action::MoveForward: {
      const float ahead = config_.forward_step + draw(n.forward_mean_m, n.forward_std_m);
      const float aside = draw(n.lateral_mean_m, n.lateral_std_m);
      const float yaw = draw(n.forward_yaw_mean_deg, n.forward_yaw_std_deg);
      moveBy(aside == 0.0f ? Eigen::Vector3f(f * ahead) : Eigen::Vector3f(f * ahead + right * aside));
      if (yaw != 0.0f) obs_.pose.yaw = wrapAngle(obs_.pose.yaw + degToRad(yaw));
      break;
    }
    case Action::TurnLeft:
    case Action::TurnRight: {
      const float sign = action == Action::TurnLeft ? 1.0f : -1.0f;
      const float angle = config_.turn_deg + draw(n.turn_mean_deg, n.turn_std_deg);
      const float ahead = draw(0.0f, n.turn_translation_std_m);
      const float aside = draw(0.0f, n.turn_translation_std_m);
      obs_.pose.yaw = wrapAngle(obs_.pose.yaw + sign * degToRad(angle));
      if (ahead != 0.0f || aside != 0.0f) moveBy(f * ahead + right * aside);
      break;
    }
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
std::shared_ptr<Renderer> Simulator::sharedRenderer() const { return renderer_; }

}  // namespace navbench::sim
