#pragma once
// FeudalNav's goal thresholds chosen from calibration samples: frames of
// shortest-path walks in train homes, each matched against its episode's
// goal and, as a negative, against another episode's goal more than 3 m
// away (a goal of the same home nearby is no negative: the frame may truly
// show it). train/GoalCalibration.h makes the samples.
//  - alpha_k: the lowest confidence (0.01 steps) at which at most 2% of the
//    negatives (own frames more than 3 m from the goal, and foreign goals)
//    override the waypoint;
//  - alpha_m and psi: the stop rule with the most stops within 1 m of the
//    goal among those that fire on at most 0.5% of frames farther away
//    (own frames beyond 1 m, and foreign goals);
//  - gate: the latent cosine distance passed by 98% of frames within 2 m.
#include "agents/feudalnav/FeudalNavConfig.h"
#include "agents/feudalnav/GoalMatch.h"

#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <vector>

namespace navbench::feudalnav {

/// One frame of a calibration walk.
struct GoalSample {
  double distance = 0.0;  ///< meters, feet to goal (the success criterion's)
  double latent = 0.0;    ///< cosine distance of the HLM features, frame to goal
  GoalEvidence own;       ///< against this episode's goal
  std::optional<GoalEvidence> foreign;  ///< against another goal more than 3 m away; empty: none
  bool foreign_same_home = false;       ///< that goal is in this frame's home
  /// Against a goal of another home (GoalSampleRequest::other_home_negatives):
  /// aliasing across homes. Not read by the thresholds.
  std::optional<GoalEvidence> other_home;
  double heading_deg = 0.0;             ///< |heading - the goal view's heading|, degrees in [0, 180]
  size_t episode = 0;                   ///< the walk it belongs to; a walk's frames are in step order
  /// goalPoseDistance against this episode's goal (GoalSampleRequest::goal_pose;
  /// +inf: no valid estimate, or not estimated).
  double pose_distance = std::numeric_limits<double>::infinity();
};

struct GoalThresholds {
  GoalConfig config;              ///< `matcher`'s matcher and match size with the chosen thresholds
  nlohmann::ordered_json report;  ///< the thresholds, recall and firing rates by distance band
};

/// `matcher`: the matcher the samples were described with (its thresholds are not read).
GoalThresholds chooseGoalThresholds(const std::vector<GoalSample>& samples, const GoalConfig& matcher = {});

/// Where each walk's first stop falls: the walk's frames in order, a frame
/// stopping when its latent distance passes the gate and the stop rule
/// fires on its own goal (as the agent checks).
struct WalkOutcomes {
  size_t walks = 0;
  size_t within = 0;  ///< the first stop within 1 m (a success)
  size_t beyond = 0;  ///< the first stop beyond 1 m (a false stop)
  double withinRate() const { return walks ? static_cast<double>(within) / static_cast<double>(walks) : 0.0; }
  double beyondRate() const { return walks ? static_cast<double>(beyond) / static_cast<double>(walks) : 0.0; }
};
/// With `pose_check`, a stop also needs the frame's pose_distance within
/// config.pose_stop_m (feudalnav+posecheck's rule).
WalkOutcomes firstStops(const std::vector<GoalSample>& samples, const GoalConfig& config, bool pose_check = false);

/// The stop thresholds chosen per episode, on the agent's own rollouts
/// (feudalnav+nostop's trajectories: until its first stop FeudalNav walks
/// as they do): alpha_m (0.01 steps) and psi (0.05 steps) with the most
/// walks whose first stop is within 1 m, among those whose first stop falls
/// beyond 1 m in at most `budget` of the walks; ties go to the stricter
/// rule. alpha_k, the gate, the stop depth and the matcher stay `current`'s:
/// they steer the walk the rollouts recorded. The report holds the choice,
/// the outcomes under `current` and the chosen, and the frontier (the most
/// first stops within 1 m at each false-stop count).
GoalThresholds chooseEpisodeThresholds(const std::vector<GoalSample>& samples, const GoalConfig& current, double budget);

/// feudalnav+posecheck's pose_stop_m chosen per episode on the same
/// rollouts (their frames carry pose_distance): of 0.3, 0.4, ..., 2.0 m, the
/// one with the most walks whose first stop is within 1 m among those with
/// first stops beyond 1 m in at most `budget` of the walks; ties go to the
/// smaller. `current`'s stop rule is kept (a rejected stop steers, as the
/// rollouts' agent did). The report lists every candidate's outcomes.
GoalThresholds choosePoseStop(const std::vector<GoalSample>& samples, const GoalConfig& current, double budget);

}  // namespace navbench::feudalnav
