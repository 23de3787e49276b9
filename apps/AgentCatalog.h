#pragma once
// Every agent the CLI can run: the built-in ones (agents/), the learned
// agents the torch plugin registers, and the families "<agent>+sling" and
// "py:<module>:<Class>" (apps/Plugins.h).
#include "agents/AgentRegistry.h"

namespace navbench::app {

/// Built-in agents first (table order), then the plugins'.
const agents::AgentRegistry& agentCatalog();

}  // namespace navbench::app
