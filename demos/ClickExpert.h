#pragma once
// A privileged synthetic teleoperator that explores a train home without a
// goal, clicking as LAVN's humans did; its actions are the Det worker's
// answer to each click (agents/DetWorker.h).
//  - Targets: frontier clusters of the ground-truth navigable map (SeenMap),
//    scored by size over geodesic distance with a penalty for revisits; a
//    target is replaced when reached, no longer a frontier, or unpaying.
//  - Clicks: agents/ClickRule.h's rule on the geodesic path to the target
//    (s ~ U[2, 4] m along it at eye level, visible, else a side edge; 15 px
//    noise); the path starts at the agent even when it stands closer to a
//    wall than the planning clearance. Floor points are never clicked: Det
//    would not move forward on them.
//  - Cornered (several decisions without a step): it turns one way only
//    until a step is free.
#include "agents/ClickRule.h"
#include "agents/DetWorker.h"
#include "nav/Geodesic.h"
#include "sim/Simulator.h"

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace navbench::demos {

/// The click rule's settings (agents/ClickRule.h) and the explorer's.
struct ExpertConfig : agents::ClickRuleConfig {
  int max_actions = 500;                      ///< LAVN's cap
  int max_decisions = 0;                      ///< 0 = no cap
  double explored = 0.95;                     ///< coverage at which the home counts as explored
  int patience = 40;                          ///< decisions without reaching a target before it is dropped
  float min_target_distance = 1.5f;           ///< meters: nearer frontiers are left to the view to sweep
  float reached = 0.75f;                      ///< meters: a target this close is reached
  int stuck_turns = 4;                        ///< decisions without a step before turning one way only
  bool avoid_bumps = true;                    ///< replace clicks whose forward step would collide (ground truth)
  float near_seen = 0.8f;                     ///< meters: cells this close to the agent count as seen
  /// Clearance the expert plans with (meters): a teleoperator keeps off the
  /// walls, so its paths use a fatter agent than the body's 0.1 m.
  float planning_radius = 0.35f;
};

/// One click and what it did.
struct Decision {
  sim::Pose pose;                 ///< where the click was made
  agents::Click click;            ///< at click_camera's size
  agents::DetActions actions;     ///< 0-2 actions, in order
  std::array<bool, 2> collided{false, false};  ///< per action: a MOVE_FORWARD that hit something
  std::string room;               ///< room label at the pose ("" when unknown)
};

struct ExpertRun {
  std::vector<Decision> decisions;
  double coverage = 0.0;  ///< seen fraction of the start island at the end
  int actions = 0;
  int forward = 0;
  int collisions = 0;
};

/// Explores from `start` with simulator `sim` (any render size; depth
/// needed), seeded by `seed`: coverage counts cells of `space` (the body's),
/// paths come from `planning` (a space built with config.planning_radius).
ExpertRun runExpert(sim::Simulator& sim, const nav::NavigableSpace& space, const nav::Geodesic& planning,
                    const sim::Pose& start, uint64_t seed, const ExpertConfig& config,
                    const std::function<std::string(const Eigen::Vector3f&)>& room_of = {});

}  // namespace navbench::demos
