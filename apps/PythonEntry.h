#pragma once
// What the navbench CLI calls in libnavbench_python_agents.so, the plugin
// that embeds the Python interpreter for Python agents (`--agent
// py:module:Class`). Loaded only when such an agent runs (apps/PythonPlugin.h).
#include "agents/Agent.h"

#include <memory>
#include <string>

namespace navbench::app {

struct PythonEntryPoints {
  int version = 1;  ///< bumped when the table changes; checked by the loader
  /// Imports `module`, checks that `cls` has reset() and act(), and returns a
  /// model whose agents are `cls(**options)`, one per episode slot.
  /// `options_yaml` is the agent options' mapping ("" = none), `source` where
  /// they came from. Throws navbench::Error with Python's message.
  std::shared_ptr<const agents::AgentModel> (*loadPythonAgent)(const std::string& module, const std::string& cls,
                                                               const std::string& options_yaml,
                                                               const std::string& source) = nullptr;
};

inline constexpr int kPythonEntryPointsVersion = 1;

}  // namespace navbench::app

/// The plugin's one exported symbol.
extern "C" const navbench::app::PythonEntryPoints* navbench_python_entry_points();
