#pragma once
// The NRNS baseline's part of the torch plugin.
#include "agents/PluginRegistry.h"

namespace navbench::nrns {

/// Adds `nrns`, `nrns+navmesh` (‡) and `train nrns`.
void registerNrnsPlugin(agents::PluginRegistry& r);

}  // namespace navbench::nrns
