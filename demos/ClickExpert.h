#pragma once
// A privileged synthetic teleoperator that explores a train home without a
// goal, clicking as LAVN's humans did; its actions are the Det worker's
// answer to each click (agents/DetWorker.h).
//  - Targets: frontier clusters of the ground-truth navigable map (SeenMap),
//    scored by size over geodesic distance with a penalty for revisits; a
//    target is replaced when reached, no longer a frontier, or unpaying.
//  - Clicks: the point s ~ U[2, 4] m along the geodesic path, lifted to eye
//    level (1.0-1.4 m above the floor) and projected into the 640x480 frame;
//    s stops at the path's first bend (at least 1 m ahead), where a walker
//    could still go straight, and the path starts at the agent even when it
//    stands closer to a wall than the planning clearance;
//    it must be visible (depth at the pixel >= its distance - 0.3 m), else s
//    shrinks; off the field of view the click goes to the side edge (0.15 W
//    or 0.85 W, mid height). Seeded Gaussian noise (15 px) is added. Floor
//    points are never clicked: Det would not move forward on them.
//  - Cornered (several decisions without a step): it turns one way only
//    until a step is free.
#include "agents/DetWorker.h"
#include "nav/Geodesic.h"
#include "sim/Simulator.h"

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace navbench::demos {

struct ExpertConfig {
  float min_ahead = 2.0f, max_ahead = 4.0f;   ///< meters along the path to the clicked point
  float min_eye = 1.0f, max_eye = 1.4f;       ///< meters above the floor of the clicked point
  bool first_leg = true;                      ///< clicked point no farther than the path's first bend
  float min_leg = 1.0f;                       ///< meters: ... unless that bend is nearer than this
  float visibility_slack = 0.3f;              ///< meters: depth at the pixel >= distance - this
  double noise_px = 15.0;                     ///< sigma of the click noise at 640x480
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
  sim::CameraSpec click_camera;               ///< the frame clicks are made in (640x480, HFOV 120)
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

/// The click for the current view (`depth` of the simulator's own size):
/// see the file comment. `path` is the geodesic path from the agent onward.
agents::Click expertClick(const std::vector<Eigen::Vector3f>& path, const sim::Pose& pose, float camera_height,
                          const cv::Mat& depth, const ExpertConfig& config, std::mt19937_64& rng,
                          bool* visible_point = nullptr);

/// Explores from `start` with simulator `sim` (any render size; depth
/// needed), seeded by `seed`: coverage counts cells of `space` (the body's),
/// paths come from `planning` (a space built with config.planning_radius).
ExpertRun runExpert(sim::Simulator& sim, const nav::NavigableSpace& space, const nav::Geodesic& planning,
                    const sim::Pose& start, uint64_t seed, const ExpertConfig& config,
                    const std::function<std::string(const Eigen::Vector3f&)>& room_of = {});

}  // namespace navbench::demos
