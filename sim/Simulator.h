#pragma once
// One agent in one scene: reset(pose) / step(action) -> observation. Owns its
// mutable state (pose, buffers); shares the immutable Scene and
// CollisionWorld with other simulators, and may share its renderer with
// simulators of the same scene on the same thread (an evaluator's batch).
// Use a Simulator from one thread only.
#include "sim/CollisionWorld.h"
#include "sim/MotionNoise.h"
#include "sim/Observation.h"
#include "sim/Renderer.h"
#include "sim/Scene.h"

#include <memory>

namespace navbench::sim {

struct SimulatorConfig {
  CameraSpec camera;                 ///< 640x480, HFOV 120 by default
  AgentShape agent;                  ///< height 1.5 m, radius 0.1 m
  float camera_height = kProtocol.camera_height_m;  ///< meters above the feet
  float forward_step = kProtocol.forward_step_m;    ///< meters per MOVE_FORWARD
  float turn_deg = kProtocol.turn_deg;              ///< degrees per TURN_LEFT / TURN_RIGHT
  bool render = true;                ///< false: motion only, no EGL context, empty rgb/depth
  bool rgb = true;                   ///< render the RGB sensor (when render is true)
  bool depth = true;                 ///< render the depth sensor (when render is true)
  /// Habitat's allow_sliding: true slides a blocked move along the wall;
  /// false stops it at first contact.
  bool sliding = true;
  ActuationNoise actuation;          ///< off by default (seedNoise picks the stream)
};

/// The protocol a simulator with `config` runs (the success radius is the
/// protocol's: the simulator does not score).
inline Protocol protocolOf(const SimulatorConfig& config) {
  Protocol p;
  p.width = config.camera.width;
  p.height = config.camera.height;
  p.hfov_deg = config.camera.hfov_deg;
  p.camera_height_m = config.camera_height;
  p.forward_step_m = config.forward_step;
  p.turn_deg = config.turn_deg;
  return p;
}

class Simulator {
 public:
  /// `collision` must have been built from `scene`. When config.render is true
  /// an EGL context is created on the calling thread.
  Simulator(std::shared_ptr<const Scene> scene, std::shared_ptr<const CollisionWorld> collision,
            SimulatorConfig config = {});
  /// The same, drawing with `renderer` (null: one of its own), which another
  /// simulator of this `scene` with the same camera made on this thread.
  /// Every frame is drawn from scratch, so the images are the same as with a
  /// renderer of its own; B simulators then hold one EGL context and one copy
  /// of the textures instead of B. Throws navbench::Error for another camera.
  Simulator(std::shared_ptr<const Scene> scene, std::shared_ptr<const CollisionWorld> collision,
            SimulatorConfig config, std::shared_ptr<Renderer> renderer);
  ~Simulator();

  /// Places the agent (feet at pose.position) and renders. Throws
  /// navbench::Error for a non-finite pose.
  const Observation& reset(const Pose& pose);
  /// Restarts the actuation noise's random stream (the evaluator seeds it
  /// per episode). No effect on a simulator without actuation noise.
  void seedNoise(uint64_t seed);
  /// Applies one action, perturbed by the actuation noise. STOP changes nothing. The returned reference stays
  /// valid (and its buffers are reused) until the next call.
  const Observation& step(Action action);
  /// Renders from any pose without moving the agent (goal images). Allocates.
  Observation renderAt(const Pose& pose);

  const Pose& pose() const;
  const SimulatorConfig& config() const;
  const Scene& scene() const;
  const CollisionWorld& collision() const;
  /// Null when config.render is false or no sensor is enabled.
  Renderer* renderer();
  /// The renderer, for another simulator of this scene on this thread.
  std::shared_ptr<Renderer> sharedRenderer() const;

 private:
  void renderInto(const Pose& pose, Observation& obs);

  std::shared_ptr<const Scene> scene_;
  std::shared_ptr<const CollisionWorld> collision_;
  SimulatorConfig config_;
  std::shared_ptr<Renderer> renderer_;
  Observation obs_;
  SeededRng noise_{0};
};

}  // namespace navbench::sim
