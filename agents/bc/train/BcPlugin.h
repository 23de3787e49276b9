#pragma once
// The behaviour-cloning baselines' part of the torch plugin.
#include "agents/PluginRegistry.h"

namespace navbench::bc {

/// Adds `bc_gru` and `bc_metric_map` to r.agents and their train commands.
void registerBcPlugin(agents::PluginRegistry& r);

}  // namespace navbench::bc
