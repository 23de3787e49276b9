#include "apps/Plugins.h"

#include "agents/sling/LastMile.h"
#include "apps/Plugin.h"
#include "core/Error.h"
#include "eval/RunDirectory.h"

#include <mutex>

namespace navbench::app {

namespace {

constexpr const char* kSlingSuffix = "+sling";

/// Loads the plugin `file` beside the executable and lets it register; ""
/// or why not (`missing`: what to install when the build left it out).
std::string registerPlugin(const std::string& file, const std::string& missing, agents::PluginRegistry& registry) {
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
    p.torch_error = registerPlugin("libnavbench_torch.so",
                                   "libtorch: install libtorch-dev (scripts/install-deps.sh) and rebuild", registry);
    // Python agents, "py:<module>:<Class>": the plugin adds their family.
    const std::string python_error = registerPlugin(
        "libnavbench_python_agents.so",
        "Python agents: install pybind11-dev and python3-dev (scripts/install-deps.sh) and rebuild", registry);
    if (!python_error.empty())
      p.agents.addFamily("py:", "py:<module>:<Class>", [python_error](const std::string& name) -> agents::AgentInfo {
        fail("agent '{}': {}", name, python_error);
      });
    agents::AgentRegistry* all = &p.agents;
    p.agents.addSuffixFamily(kSlingSuffix, std::string("<agent>") + kSlingSuffix, [all](const std::string& name) {
      const std::string inner = name.substr(0, name.size() - std::char_traits<char>::length(kSlingSuffix));
      const agents::AgentInfo* info = all->find(inner);
      if (!info) fail("unknown agent '{}' (in '{}')", inner, name);
      return sling::lastMileAgentInfo(*info);
    });
  });
  return p;
}

const agents::PluginCommand* findPluginCommand(const std::string& group, const std::string& name) {
  for (const agents::PluginCommand& c : plugins().commands)
    if (c.group == group && c.name == name) return &c;
  return nullptr;
}

}  // namespace navbench::app
