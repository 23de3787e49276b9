#pragma once
// What a simulator step returns. Agents see rgb, depth and collided only; pose
// is for metrics and privileged agents.
#include "sim/Pose.h"

#include <opencv2/core.hpp>

namespace navbench::sim {

enum class Action { MoveForward = 0, TurnLeft = 1, TurnRight = 2, Stop = 3 };

/// "move_forward", "turn_left", "turn_right", "stop".
const char* actionName(Action a);
/// Parses the names above; throws navbench::Error on anything else.
Action parseAction(const std::string& name);

struct Observation {
  cv::Mat rgb;            ///< height x width, CV_8UC3, RGB order; buffer reused between steps
  cv::Mat depth;          ///< height x width, CV_32FC1, meters along the optical axis; 0 = no geometry
  bool collided = false;  ///< the last MOVE_FORWARD hit something (and slid or stopped)
  float moved = 0.0f;     ///< meters actually moved by the last action
  Pose pose;              ///< ground truth, for metrics only; agents must not read it
};

}  // namespace navbench::sim
