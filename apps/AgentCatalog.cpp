#include "apps/AgentCatalog.h"

#include "agents/bc/BcConfig.h"
#include "agents/feudalnav/FeudalNavAgent.h"
#include "agents/sling/LastMile.h"
#include "apps/PythonPlugin.h"
#include "apps/TorchPlugin.h"

namespace navbench::app {

const agents::AgentRegistry& agentCatalog() {
  static const agents::AgentRegistry catalog = [] {
    agents::AgentRegistry r = agents::AgentRegistry::builtin();
    // Learned agents: their options are checked here, their models load
    // through the torch plugin on first use.
    r.add(feudalnav::describeFeudalNavAgent(
        [](const feudalnav::FeudalNavOptions& o) { return torchPlugin().loadFeudalNav(o); },
        NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/model.json"));
    for (const bc::BcKind kind : {bc::BcKind::Gru, bc::BcKind::MetricMap})
      r.add(bc::describeBcAgent(
          kind, [](const bc::BcOptions& o) { return torchPlugin().loadBc(o); },
          std::string(NAVBENCH_SOURCE_DIR "/models/") + bc::bcKindName(kind) + "-cpu/model.json"));
    // Wrappers: SLING's last mile around an agent above.
    r.add(sling::lastMileAgentInfo(*r.find("feudalnav")));
    r.add(sling::lastMileAgentInfo(*r.find("bc_gru")));
    // Python agents, by module and class.
    r.addFamily("py:", "py:<module>:<Class>", pythonAgentInfo);
    return r;
  }();
  return catalog;
}

}  // namespace navbench::app
