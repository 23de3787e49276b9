#pragma once
// What the navbench CLI calls in libnavbench_python_agents.so, the plugin
// that embeds the Python interpreter for Python agents (`--agent
// py:module:Class`). Loaded only when such an agent runs (apps/PythonPlugin.h).
#include "agents/Agent.h"

#include <memory>
#include <string>

namespace navbench::app {

/// What a Python agent class declares about itself in class attributes:
/// `sensors` (names from "rgb", "depth"; default both) and `uses_pose`
/// (a bool; default False).
struct PythonAgentDeclaration {
  agents::Sensors sensors;  ///< the camera sensors the class reads (goal image included)
  bool uses_pose = false;   ///< the class reads the true pose (obs["pose"])
};

struct PythonEntryPoints {
  int version = 2;  ///< bumped when the table changes; checked by the loader
  /// Imports `module` and returns what its class `cls` declares. `agent` is
  /// the agent's name (py:module:Class) for messages. Throws navbench::Error
  /// naming the agent, the attribute and its value for a bad declaration, or
  /// with Python's message when the class cannot be imported.
  PythonAgentDeclaration (*describePythonAgent)(const std::string& module, const std::string& cls,
                                                const std::string& agent) = nullptr;
  /// Imports `module`, checks that `cls` has reset() and act(), and returns a
  /// model whose agents are `cls(**options)`, one per episode slot, seeing
  /// only what `declared` says (describePythonAgent's answer).
  /// `options_yaml` is the agent options' mapping ("" = none), `source` where
  /// they came from. Throws navbench::Error with Python's message.
  std::shared_ptr<const agents::AgentModel> (*loadPythonAgent)(const std::string& module, const std::string& cls,
                                                               const PythonAgentDeclaration& declared,
                                                               const std::string& options_yaml,
                                                               const std::string& source) = nullptr;
};

inline constexpr int kPythonEntryPointsVersion = 2;

}  // namespace navbench::app

/// The plugin's one exported symbol.
extern "C" const navbench::app::PythonEntryPoints* navbench_python_entry_points();
