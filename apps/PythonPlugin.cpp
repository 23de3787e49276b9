#include "apps/PythonPlugin.h"

#include "apps/Plugin.h"
#include "apps/PythonEntry.h"
#include "core/Error.h"

#include <mutex>
#include <regex>

namespace navbench::app {

namespace {

const PythonEntryPoints& pythonPlugin() {
  static const PythonEntryPoints* table = nullptr;
  static std::string error;
  static std::once_flag once;
  std::call_once(once, [] {
    table = pluginTable<PythonEntryPoints>(
        "libnavbench_python_agents.so", "navbench_python_entry_points",
        "Python agents: install pybind11-dev and python3-dev (scripts/install-deps.sh) and rebuild",
        kPythonEntryPointsVersion, error);
  });
  if (!table) fail("{}", error);
  return *table;
}

}  // namespace

agents::AgentInfo pythonAgentInfo(const std::string& name) {
  static const std::regex form(R"(py:([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*):([A-Za-z_][A-Za-z0-9_]*))");
  std::smatch m;
  if (!std::regex_match(name, m, form))
    fail("agent '{}': a Python agent is named py:<module>:<Class> (e.g. py:my_agents:RandomAgent)", name);
  const std::string module = m[1], cls = m[2];
  agents::AgentInfo info;
  info.name = name;
  info.summary = "Python agent " + module + "." + cls;
  // The class's `sensors` and `uses_pose`, read once: the evaluator renders
  // only the declared sensors and hands the pose only to uses_pose classes.
  const PythonAgentDeclaration declared = pythonPlugin().describePythonAgent(module, cls, name);
  info.sensors = declared.sensors;
  info.uses_pose = declared.uses_pose;
  info.configure = [module, cls, declared](agents::AgentOptions& o) {
    const std::string yaml = o.takeAll(), source = o.source();
    return agents::ModelLoader([module, cls, declared, yaml, source] {
      return pythonPlugin().loadPythonAgent(module, cls, declared, yaml, source);
    });
  };
  return info;
}

}  // namespace navbench::app
