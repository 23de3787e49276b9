#include "apps/AgentCatalog.h"

namespace navbench::app {

const agents::AgentRegistry& agentCatalog() {
  static const agents::AgentRegistry catalog = [] {
    agents::AgentRegistry r = agents::AgentRegistry::builtin();
    // A learned agent target adds itself here, e.g.
    //   feudalnav::registerAgents(r);   (agents/feudalnav/, links learn/ and libtorch)
    return r;
  }();
  return catalog;
}

}  // namespace navbench::app
