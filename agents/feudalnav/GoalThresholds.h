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
};

struct GoalThresholds {
  GoalConfig config;              ///< `matcher`'s matcher and match size with the chosen thresholds
  nlohmann::ordered_json report;  ///< the thresholds, recall and firing rates by distance band
};

/// `matcher`: the matcher the samples were described with (its thresholds are not read).
GoalThresholds chooseGoalThresholds(const std::vector<GoalSample>& samples, const GoalConfig& matcher = {});

}  // namespace navbench::feudalnav
