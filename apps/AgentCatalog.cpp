#include "apps/AgentCatalog.h"

#include "apps/Plugins.h"

namespace navbench::app {

const agents::AgentRegistry& agentCatalog() { return plugins().agents; }

}  // namespace navbench::app
