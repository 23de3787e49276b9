#include "apps/Plugins.h"

#include "agents/sling/LastMile.h"
#include "apps/Plugin.h"
#include "apps/PythonPlugin.h"
#include "core/Error.h"
#include "eval/RunDirectory.h"

#include <mutex>

namespace navbench::app {

namespace {

constexpr const char* kSlingSuffix = "+sling";

/// Loads libnavbench_torch.so and lets it register; "" or why not.
std::string registerTorchPlugin(agents::PluginRegistry& registry) {
  const std::string file = "libnavbench_torch.so";
  const std::string missing = "libtorch: install libtorch-dev (scripts/install-deps.sh) and rebuild";
  std::string error;
  void* abi = pluginEntry(file, "navbench_plugin_abi", missing, error);
  if (!abi) return error;
  if (reinterpret_cast<int (*)()>(abi)() != agents::kPluginAbi)
    return file + " is from another navbench build (plugin ABI mismatch): rebuild";
  void* reg = pluginEntry(file, "navbench_plugin_register", missing, error);
  if (!reg) return error;
  reinterpret_cast<void (*)(agents::PluginRegistry*)>(reg)(&registry);
  return "";
}

}  // namespace

const Plugins& plugins() {
  static Plugins p;
  static std::once_flag once;
  std::call_once(once, [] {
    p.agents = agents::AgentRegistry::builtin();
    agents::PluginRegistry registry{p.agents, p.commands, [] { return eval::processProvenanceJson(); }};
    p.torch_error = registerTorchPlugin(registry);
    agents::AgentRegistry* all = &p.agents;
    p.agents.addSuffixFamily(kSlingSuffix, std::string("<agent>") + kSlingSuffix, [all](const std::string& name) {
      const std::string inner = name.substr(0, name.size() - std::char_traits<char>::length(kSlingSuffix));
      const agents::AgentInfo* info = all->find(inner);
      if (!info) fail("unknown agent '{}' (in '{}')", inner, name);
      return sling::lastMileAgentInfo(*info);
    });
    p.agents.addFamily("py:", "py:<module>:<Class>", pythonAgentInfo);
  });
  return p;
}

const agents::PluginCommand* findPluginCommand(const std::string& group, const std::string& name) {
  for (const agents::PluginCommand& c : plugins().commands)
    if (c.group == group && c.name == name) return &c;
  return nullptr;
}

}  // namespace navbench::app
