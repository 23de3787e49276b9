// Agent configs (YAML) as `eval --agent NAME --agent-config FILE` reads them,
// for every agent the CLI registers, learned ones included (their models are
// not loaded: a config is checked before any model is).
// Input: one byte (the agent, modulo the registry's size), then the file.
#include "agents/AgentRegistry.h"
#include "agents/bc/BcConfig.h"
#include "agents/ddppo/DdppoConfig.h"
#include "agents/feudalnav/FeudalNavAgent.h"
#include "agents/nrns/NrnsConfig.h"
#include "agents/sling/LastMile.h"
#include "fuzz/FuzzSupport.h"

namespace {

using namespace navbench;

const agents::AgentRegistry& registry() {
  static const agents::AgentRegistry r = [] {
    agents::AgentRegistry r = agents::AgentRegistry::builtin();
    auto never = [](const auto&) -> std::shared_ptr<const agents::AgentModel> { std::abort(); };
    r.add(feudalnav::describeFeudalNavAgent(never, NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/model.json"));
    for (const bc::BcKind kind : {bc::BcKind::Gru, bc::BcKind::MetricMap})
      r.add(bc::describeBcAgent(kind, never,
                                std::string(NAVBENCH_SOURCE_DIR "/models/") + bc::bcKindName(kind) + "-cpu/model.json"));
    r.add(sling::lastMileAgentInfo(*r.find("feudalnav")));
    r.add(sling::lastMileAgentInfo(*r.find("bc_gru")));
    for (const nrns::GhostValidity v : {nrns::GhostValidity::Depth, nrns::GhostValidity::Navmesh})
      r.add(nrns::describeNrnsAgent(v, never, NAVBENCH_SOURCE_DIR "/models/nrns-cpu/model.json"));
    r.add(ddppo::describeDdppoAgent(never, NAVBENCH_SOURCE_DIR "/models/ddppo-cpu/model.json"));
    return r;
  }();
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::vector<std::string> names = registry().names();
  const std::string& name = names[data[0] % names.size()];
  const std::filesystem::path file = fuzz::scratchDir() / "agent.yaml";
  fuzz::writeBytes(file, data + 1, size - 1);
  fuzz::refuseOnlyWithNavbenchError([&] {
    const agents::AgentSpec spec = registry().resolveFile(name, file.string());
    (void)spec.optionsYaml();
  });
  return 0;
}
