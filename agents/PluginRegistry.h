#pragma once
// What a plugin (libnavbench_torch.so, libnavbench_python_agents.so) adds to
// navbench when it is loaded: agents, into the catalogue, and subcommands
// (`navbench train <agent>`, `navbench viz ...`), each parsing its own
// arguments. A plugin exports two C functions (the loader is apps/Plugin.h):
//   int navbench_plugin_abi(void)                      kPluginAbi of its build
//   void navbench_plugin_register(navbench::agents::PluginRegistry*)
// Inside the torch plugin each learned agent contributes one registration
// function (apps/CMakeLists.txt collects them), so a new agent edits no
// shared list.
#include "agents/AgentRegistry.h"

#include <functional>
#include <string>
#include <vector>

namespace navbench::agents {

/// Bumped when AgentInfo, AgentRegistry or PluginCommand change layout: a
/// plugin from another build is refused.
inline constexpr int kPluginAbi = 1;

/// A subcommand a plugin adds: `navbench <group> <name> ARGS...`.
struct PluginCommand {
  std::string group;    ///< "train", "viz", "bench"
  std::string name;     ///< e.g. "feudalnav"
  std::string summary;  ///< one line for --help
  /// Parses `args` (what follows `navbench GROUP NAME`; --help included) and
  /// runs the command; returns the exit code. Throws navbench::Error for bad
  /// input.
  std::function<int(const std::vector<std::string>& args)> run;
};

/// Where a plugin registers what it brings, and what the host offers it.
struct PluginRegistry {
  AgentRegistry& agents;
  std::vector<PluginCommand>& commands;
  /// The host's provenance of this process as JSON text (git revision,
  /// library versions, host, command line without machine paths), for the
  /// manifests a command writes.
  std::function<std::string()> provenance_json;
};

}  // namespace navbench::agents
