#include "sim/Observation.h"

#include "core/Error.h"

namespace navbench::sim {

const char* actionName(Action a) {
  switch (a) {
    case Action::MoveForward: return "move_forward";
    case Action::TurnLeft: return "turn_left";
    case Action::TurnRight: return "turn_right";
    case Action::Stop: return "stop";
  }
  return "unknown";
}

Action parseAction(const std::string& name) {
  for (Action a : {Action::MoveForward, Action::TurnLeft, Action::TurnRight, Action::Stop}) {
    if (name == actionName(a)) return a;
  }
  fail("unknown action '{}' (expected move_forward, turn_left, turn_right or stop)", name);
}

}  // namespace navbench::sim
