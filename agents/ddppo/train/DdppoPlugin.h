#pragma once
// The DD-PPO baseline's part of the torch plugin.
#include "agents/PluginRegistry.h"

namespace navbench::ddppo {

/// Adds `ddppo`, `train ddppo`, `bench ddppo` and `viz curve`.
void registerDdppoPlugin(agents::PluginRegistry& r);

}  // namespace navbench::ddppo
