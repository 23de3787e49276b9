#pragma once
// Every agent the CLI can run: the built-in ones (agents/) plus each learned
// agent target linked into the CLI, registered here explicitly so that no
// library below apps/ ever links a learned agent (or libtorch).
#include "agents/AgentRegistry.h"

namespace navbench::app {

/// Built-in agents first (table order), then the linked agent targets.
const agents::AgentRegistry& agentCatalog();

}  // namespace navbench::app
