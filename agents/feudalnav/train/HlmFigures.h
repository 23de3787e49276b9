#pragma once
// The high-level manager's figures and speed from a trained model directory
// (`navbench viz latent`, `viz mpm`, `bench hlm`; HlmFigures.cpp says what
// each computes), as plugin commands.
#include "agents/PluginRegistry.h"

namespace navbench::feudalnav {

/// Adds `viz latent`, `viz mpm` and `bench hlm` to `r`.
void registerHlmFigureCommands(agents::PluginRegistry& r);

}  // namespace navbench::feudalnav
