#pragma once
// The `feudalnav` agent (torch-free header; the model lives in the torch
// plugin). Each decision, for every episode of a worker's batch at once:
//  1. the frame's HLM feature (SMoG encoder) and its map location (isomap
//     imitator); the memory proxy map grows by it;
//  2. where the feature is within the gate of the goal's, the frame's
//     keypoints against the goal image (GoalMatch.h): STOP by the stop rule,
//     or the matched keypoints' mean as the waypoint (override);
//  3. otherwise WayNet's waypoint, from the frame(s) and the map view;
//  4. the worker turns the waypoint into actions: Det's 0-2 (the second one
//     is taken at the next step without a new decision; none: a turn towards
//     the waypoint's side), or Cl's one;
//  5. FeudalNavOptions' turn rules (ours, not the paper's): no turn straight
//     after the opposite one (no_reversal), a spin breaker (max_turns).
// It never reads pose (privileged() is false) and draws no random numbers.
#include "agents/Agent.h"
#include "agents/AgentRegistry.h"
#include "agents/feudalnav/FeudalNavConfig.h"

#include <functional>
#include <map>
#include <memory>

namespace navbench::feudalnav {

/// The model of `options` (its directory's model.json and components).
/// Throws navbench::Error naming a missing component and how to train it.
std::shared_ptr<const agents::AgentModel> loadFeudalNavModel(const FeudalNavOptions& options);

/// The registry entry: `feudalnav` with options model, mpm, waynet, worker,
/// goal_every, no_reversal, max_turns, torch_threads; `load` builds the model (the CLI passes the plugin's
/// loadFeudalNavModel). `default_model` is the shipped model directory.
/// Table 2's module columns of resolved FeudalNav options: "mpm" (-, C, A,
/// H), "waynet" (RGB, RGBD, 3 RGBD, RGBD-M, 3 RGBD-M) and "llw" (Det, Cl), as
/// the paper prints them; an option that is absent gives no column. Throws
/// navbench::Error naming the option for a value FeudalNav does not take.
std::map<std::string, std::string> feudalNavTableColumns(const std::map<std::string, std::string>& options);

/// A named entry beside FeudalNav's own (FeudalNavOptions says what each does).
struct FeudalNavVariant {
  bool oracle_stop = false, oracle_waypoint = false;  ///< privileged: "+oracle_stop", "+oracle_waypoint"
  bool confirm = false;                               ///< "+confirm"
  bool no_stop = false;                               ///< "+nostop": rollouts for goal calibration
  bool pose_check = false;                            ///< "+posecheck": a stop confirmed by the goal's pose
};

/// `variant` makes the entries "feudalnav+confirm", "feudalnav+nostop", "feudalnav+posecheck" and the privileged
/// component oracles "feudalnav+oracle_stop", "feudalnav+oracle_waypoint" and
/// "feudalnav+oracle_stop+oracle_waypoint", with the same options.
agents::AgentInfo describeFeudalNavAgent(std::function<std::shared_ptr<const agents::AgentModel>(const FeudalNavOptions&)> load,
                                         std::string default_model, FeudalNavVariant variant = {});

}  // namespace navbench::feudalnav
