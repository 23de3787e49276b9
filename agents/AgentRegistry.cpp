#include "agents/AgentRegistry.h"

#include "core/Error.h"

#include <fmt/ranges.h>

#include <filesystem>

namespace navbench::agents {

// Declarations of every built-in agent's describe function.
#define NAVBENCH_AGENT(Name) AgentInfo describe##Name();
#include "agents/BuiltinAgents.def"
#undef NAVBENCH_AGENT

AgentSpec::AgentSpec(AgentInfo info, YAML::Node resolved)
    : info_(std::move(info)), resolved_(std::move(resolved)) {}

std::unique_ptr<Agent> AgentSpec::create() const {
  AgentOptions options(YAML::Clone(resolved_), "resolved options of '" + info_.name + "'");
  std::unique_ptr<Agent> agent = info_.create(options);
  NAVBENCH_ASSERT(agent != nullptr);
  NAVBENCH_ASSERT(agent->privileged() == info_.privileged);
  return agent;
}

const AgentRegistry& AgentRegistry::builtin() {
  static const AgentRegistry registry = [] {
    AgentRegistry r;
#define NAVBENCH_AGENT(Name) r.add(describe##Name());
#include "agents/BuiltinAgents.def"
#undef NAVBENCH_AGENT
    return r;
  }();
  return registry;
}

void AgentRegistry::add(AgentInfo info) {
  if (info.name.empty()) fail("an agent needs a name");
  if (find(info.name)) fail("agent '{}' is registered twice", info.name);
  NAVBENCH_ASSERT(static_cast<bool>(info.create));
  agents_.push_back(std::move(info));
}

std::vector<std::string> AgentRegistry::names() const {
  std::vector<std::string> out;
  for (const AgentInfo& a : agents_) out.push_back(a.name);
  return out;
}

const AgentInfo* AgentRegistry::find(const std::string& name) const {
  for (const AgentInfo& a : agents_) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

AgentSpec AgentRegistry::resolve(const std::string& name, const YAML::Node& config,
                                 const std::string& source) const {
  const AgentInfo* info = find(name);
  if (!info) fail("unknown agent '{}' (known agents: {})", name, fmt::join(names(), ", "));
  AgentOptions options(config, source);
  // Building one instance validates every option value the agent reads.
  info->create(options);
  options.requireAllUsed(name);
  return AgentSpec(*info, YAML::Clone(options.resolved()));
}

AgentSpec AgentRegistry::resolveFile(const std::string& name, const std::string& path) const {
  if (path.empty()) return resolve(name);
  if (!find(name)) return resolve(name);  // the unknown-agent error comes first
  if (!std::filesystem::is_regular_file(path)) fail("agent config '{}' does not exist", path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail("agent config '{}' is not valid YAML: {}", path, e.what());
  }
  if (root && root.IsMap()) {
    const YAML::Node& constRoot = root;
    if (YAML::Node nested = constRoot["agent_options"]) {
      // A config.yaml written by `navbench eval`: options sit under agent_options.
      return resolve(name, nested, path + ": agent_options");
    }
  }
  return resolve(name, root, path);
}

}  // namespace navbench::agents
