#pragma once
// Collision queries against a static scene, on Bullet. Built once from a
// Scene, then immutable: every const method is safe to call from many threads
// at once (simulators on worker threads share one CollisionWorld).
#include "sim/Scene.h"

#include <Eigen/Core>

#include <memory>
#include <optional>

namespace navbench::sim {

/// The agent's body: a vertical cylinder/capsule standing on the floor.
struct AgentShape {
  float height = 1.5f;     ///< meters, feet to head
  float radius = 0.1f;     ///< meters
  float max_climb = 0.2f;  ///< meters; steps/ramps the feet may rise or drop per move
};

/// Result of a forward move.
struct MoveResult {
  Eigen::Vector3f position;  ///< where the feet end up (on the floor)
  bool collided = false;     ///< the body touched geometry on the way (slid or stopped)
  float distance = 0.0f;     ///< horizontal meters actually travelled
};

class CollisionWorld {
 public:
  /// Builds a static BVH triangle mesh of every triangle in `scene`.
  explicit CollisionWorld(const Scene& scene, AgentShape agent = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  const AgentShape& agent() const;
  size_t triangleCount() const;

  /// True when an agent whose feet are at `feet` overlaps no geometry (the
  /// floor it stands on excepted: the body starts max_climb above the feet).
  bool isFree(const Eigen::Vector3f& feet) const;

  /// Height of the first surface below `from` (ray straight down, at most
  /// `max_drop` meters); nullopt when there is none.
  std::optional<float> floorBelow(const Eigen::Vector3f& from, float max_drop = 100.0f) const;

  /// Distance from `origin` along unit `direction` to the first hit, or +inf
  /// when nothing is hit within `max_distance`.
  float raycast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                float max_distance = 1000.0f) const;

  /// Moves the agent from `feet` by the horizontal `displacement` the way
  /// Habitat's agent moves: a swept body test that stops before contact and
  /// slides the remainder along the wall, never penetrating geometry, then
  /// settles the feet on the floor below (within max_climb). If no floor is
  /// found the agent does not move. `slide` false (Habitat's allow_sliding
  /// off): the move ends at the first wall contact instead.
  MoveResult move(const Eigen::Vector3f& feet, const Eigen::Vector3f& displacement, bool slide = true) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace navbench::sim
