#pragma once
// SLING's last mile as a wrapper around any agent: the current frame is
// matched against the goal (GoalPose.h) every step while an estimate is
// held, else every check_every-th step and on each frame the wrapped agent's
// own goal check described (their keypoints and match are shared through the
// step's FrameMemo). Once two estimates of the goal camera's pose agree the
// wrapper drives there itself (turn towards it, step forward where depth is
// clear) and stops within a radius of it. Between
// estimates it dead-reckons on the actions it commanded (never on the
// simulator's pose). With no estimate, or a stale one, or the way ahead
// blocked, the wrapped agent acts (batched as it would be alone) and its
// actions are dead-reckoned too.
#include "agents/Agent.h"
#include "agents/AgentRegistry.h"
#include "perception/GoalPose.h"

#include <memory>

namespace navbench::sling {

struct LastMileConfig {
  perception::GoalPoseConfig pose;
  int max_features = 1024;       ///< ORB keypoints per image (matched at the observation's size)
  double stop_radius_m = 0.5;    ///< stop once the goal is estimated this close (the success radius is 1 m)
  double aim_deg = 10.0;         ///< turn towards the goal while its bearing is farther off than this
  int max_dead_reckoning = 12;   ///< steps without a fresh estimate before the wrapped agent takes over again
                                 ///< (and before an unconfirmed estimate is forgotten)
  int check_every = 2;           ///< with no estimate held: try one every k-th step, or where the wrapped agent
                                 ///< described the frame already (FeudalNav checks its goal every 2nd step)
  double confirm_m = 0.4;        ///< an estimate is used once the next one (dead-reckoned) agrees within this
  double min_clearance_m = 0.4;  ///< forward only while the depth window ahead is this clear (DetWorker.h)
};

/// The goal in the agent's frame: meters ahead and to the left.
struct GoalTarget {
  double forward = 0.0, left = 0.0;
};

/// The target after `action` (the previous step's) took effect: a turn of
/// the protocol's angle rotates it, a forward step that did not collide
/// brings it the protocol's step closer.
GoalTarget deadReckon(GoalTarget target, sim::Action action, bool collided, const Protocol& protocol);

/// The wrapper's own action towards `target` into `action`: Stop within the
/// radius, a turn while the bearing is off, else forward. False (no action)
/// when the goal is ahead but the way is blocked: the wrapped agent steers.
bool driveTowards(const GoalTarget& target, const cv::Mat& depth, const LastMileConfig& config, sim::Action& action);

/// `inner` wrapped with the last mile.
std::shared_ptr<const agents::AgentModel> withLastMile(std::shared_ptr<const agents::AgentModel> inner,
                                                       const LastMileConfig& config);

/// The registry entry "<inner>+sling": the inner agent's options plus
/// sling_stop_radius_m, sling_aim_deg, sling_max_dead_reckoning,
/// sling_check_every and sling_min_matches. The camera's field of view and the
/// step sizes are the episode's protocol (EpisodeStart::protocol).
agents::AgentInfo lastMileAgentInfo(const agents::AgentInfo& inner);

}  // namespace navbench::sling
