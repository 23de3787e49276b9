#pragma once
// What the navbench CLI can run beyond its own commands: the built-in agents
// plus every agent and command the plugins beside the executable register
// (agents/PluginRegistry.h). libnavbench_torch.so (the learned agents, their
// training and figures) is loaded on first use, so commands that need no
// learned agent start without libtorch; libnavbench_python_agents.so adds
// the Python agents' family, whose interpreter starts on the first py: agent.
#include "agents/AgentRegistry.h"
#include "agents/PluginRegistry.h"

#include <string>
#include <vector>

namespace navbench::app {

struct Plugins {
  /// Built-in agents (table order), the torch plugin's, and the families
  /// "<agent>+sling" (SLING's last mile around any of them) and
  /// "py:<module>:<Class>".
  agents::AgentRegistry agents;
  std::vector<agents::PluginCommand> commands;
  /// Why the torch plugin is not loaded ("" when it is): its agents and
  /// commands are then missing.
  std::string torch_error;
};

/// Loaded once, thread-safe.
const Plugins& plugins();

/// The plugin command `group name`, or null.
const agents::PluginCommand* findPluginCommand(const std::string& group, const std::string& name);

}  // namespace navbench::app
