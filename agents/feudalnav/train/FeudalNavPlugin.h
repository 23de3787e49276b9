#pragma once
// FeudalNav's part of the torch plugin: its agent and commands.
#include "agents/PluginRegistry.h"

namespace navbench::feudalnav {

/// Adds `feudalnav` to r.agents and FeudalNav's train, viz and bench
/// commands to r.commands.
void registerFeudalNavPlugin(agents::PluginRegistry& r);

}  // namespace navbench::feudalnav
